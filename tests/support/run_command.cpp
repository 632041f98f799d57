#include "support/run_command.h"

#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "support/paths.h"

namespace librarian::testing {
namespace {
std::string quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

CommandResult run_librarian(const std::string& arguments, const std::string& environment,
                            const std::string& input_file) {
  return run_program(librarian_binary(), arguments, environment, input_file);
}

CommandResult run_program(const std::filesystem::path& program, const std::string& arguments,
                          const std::string& environment, const std::string& input_file) {
  TempDir dir("command");
  const auto out = dir.path() / "stdout.txt";
  const auto err = dir.path() / "stderr.txt";
  const std::string command = environment + (environment.empty() ? "" : " ") + quoted(program.string()) + " " +
                              arguments + " >" + quoted(out.string()) + " 2>" + quoted(err.string()) + " <" +
                              quoted(input_file);
  const int status = std::system(command.c_str());
  CommandResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.stdout_text = read_file(out);
  result.stderr_text = read_file(err);
  return result;
}

}  // namespace librarian::testing
