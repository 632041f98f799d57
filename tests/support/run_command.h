#pragma once
// Runs the built `librarian` binary as a user would, capturing its exit code and output.

#include <filesystem>
#include <string>

namespace librarian::testing {

struct CommandResult {
  int exit_code = -1;
  std::string stdout_text;
  std::string stderr_text;
};

/// Runs `librarian <arguments>` through the shell, with `environment` ("NAME=value ...")
/// prefixed to the command line and standard input from `input_file` (default: none).
CommandResult run_librarian(const std::string& arguments, const std::string& environment = "",
                            const std::string& input_file = "/dev/null");

/// Runs `program <arguments>` the same way.
CommandResult run_program(const std::filesystem::path& program, const std::string& arguments,
                          const std::string& environment = "", const std::string& input_file = "/dev/null");

}  // namespace librarian::testing
