#pragma once
/// @file
/// A shelf key: a byte string whose plain byte order is the shelf order of call numbers, for
/// databases and indexes (SQLite orders TEXT by bytes).

#include <string>

#include "librarian/lcc/call_number.h"

namespace librarian::lcc {

/// The key of `number`: fields in order (class letters, class number, its decimal, class
/// date; the cutters and the dates among them, then an empty field; each caption's word,
/// number and date), numbers zero-padded, each field closed by a space, which sorts below
/// anything a field holds; so byte order equals compare(), and the key is printable. Equal
/// keys mean compare() says equal. The layout changed with the forms of maps and music (the
/// library database's schema version 2); keys of version 1 are not comparable with these.
std::string shelf_key(const CallNumber& number);

}  // namespace librarian::lcc
