#pragma once
/// @file
/// `librarian lcc`: sort, check and key call numbers.

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "librarian/lcc/call_number.h"

namespace librarian::app {

/// Reads call numbers one a line from `in` and writes them to `out` in shelf order (stable for
/// equal ones). Invalid lines (by `grammar`) go to `err` as "line N: <reason>"; returns 2
/// when there were any, unless `skip_invalid`. Blank lines are ignored.
int sort_call_numbers(std::istream& in, std::ostream& out, std::ostream& err, bool skip_invalid,
                      lcc::Grammar grammar = lcc::Grammar::shelflisting);

/// Prints each code's canonical form, or "<code>: error: <reason>"; 2 when any was invalid.
int check_call_numbers(const std::vector<std::string>& codes, std::ostream& out, std::ostream& err,
                       lcc::Grammar grammar = lcc::Grammar::shelflisting);

/// Adds `lcc sort`, `lcc check`, `lcc key` and returns what runs the one that was parsed.
std::function<int()> add_lcc_command(CLI::App& app);

}  // namespace librarian::app
