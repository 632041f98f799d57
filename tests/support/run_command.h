#pragma once
// Runs the built `librarian` binary as a user would, capturing its exit code and output.

#include <filesystem>
#include <optional>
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

/// `librarian <arguments>` running in the background (a server for the test's client), its
/// output going to files; killed when destroyed if still running.
class BackgroundCommand {
 public:
  explicit BackgroundCommand(const std::string& arguments);
  ~BackgroundCommand();
  BackgroundCommand(const BackgroundCommand&) = delete;
  BackgroundCommand& operator=(const BackgroundCommand&) = delete;

  /// Waits up to `seconds` for it to end: its result, or nullopt (still running).
  std::optional<CommandResult> wait(double seconds);
  /// Sends SIGTERM.
  void terminate();
  /// Sends SIGKILL and waits for the end.
  void kill();
  /// What it wrote to stderr so far.
  std::string stderr_so_far() const;

 private:
  std::filesystem::path out_;
  std::filesystem::path err_;
  std::filesystem::path dir_;
  int pid_ = -1;
  std::optional<CommandResult> result_;
};

}  // namespace librarian::testing
