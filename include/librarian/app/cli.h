#pragma once
/// @file
/// The `librarian` command line.

#include <cstdint>
#include <string>

namespace librarian::app {

/// Exit codes of every subcommand.
enum ExitCode : int { kSuccess = 0, kRuntimeFailure = 1, kBadInput = 2 };

/// Seeds A..B, both included.
struct SeedRange {
  std::uint64_t first = 1;
  std::uint64_t last = 1;
};
/// Parses "A..B" or "A" given to `option`. @throws InputError naming the option and the text.
SeedRange parse_seed_range(const std::string& text, const std::string& option);

/// Parses the arguments, runs the subcommand and returns its exit code. Never throws.
int run_cli(int argc, const char* const* argv);

}  // namespace librarian::app
