#pragma once
/// @file
/// `librarian lcc`: sort, check and key call numbers.

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace librarian::app {

/// Reads call numbers one a line from `in` and writes them to `out` in shelf order (stable for
/// equal ones). Invalid lines go to `err` as "line N: <reason>"; returns 2 when there were
/// any, unless `skip_invalid`. Blank lines are ignored.
int sort_call_numbers(std::istream& in, std::ostream& out, std::ostream& err, bool skip_invalid);

/// Prints each code's canonical form, or "<code>: error: <reason>"; 2 when any was invalid.
int check_call_numbers(const std::vector<std::string>& codes, std::ostream& out, std::ostream& err);

/// Adds `lcc sort`, `lcc check`, `lcc key` and returns what runs the one that was parsed.
std::function<int()> add_lcc_command(CLI::App& app);

}  // namespace librarian::app
