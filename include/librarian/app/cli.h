#pragma once
/// @file
/// The `librarian` command line.

namespace librarian::app {

/// Exit codes of every subcommand.
enum ExitCode : int { kSuccess = 0, kRuntimeFailure = 1, kBadInput = 2 };

/// Parses the arguments, runs the subcommand and returns its exit code. Never throws.
int run_cli(int argc, const char* const* argv);

}  // namespace librarian::app
