#pragma once
/// @file
/// A shelf key: a byte string whose plain byte order is the shelf order of call numbers, for
/// databases and indexes (SQLite orders TEXT by bytes).

#include <string>

#include "librarian/lcc/call_number.h"

namespace librarian::lcc {

/// The key of `number`: fields in order (class letters, class number, its decimal, class
/// date, three cutters, year, extra parts), numbers zero-padded, each field closed by a space,
/// which sorts below anything a field holds; so byte order equals compare(), and the key is
/// printable. Equal keys mean compare() says equal.
std::string shelf_key(const CallNumber& number);

}  // namespace librarian::lcc
