#include "support/run_command.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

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

BackgroundCommand::BackgroundCommand(const std::string& arguments) {
  static int count = 0;
  dir_ = std::filesystem::temp_directory_path() /
         ("librarian_background_" + std::to_string(::getpid()) + "_" + std::to_string(count++));
  std::filesystem::create_directories(dir_);
  out_ = dir_ / "stdout.txt";
  err_ = dir_ / "stderr.txt";
  const std::string command = "exec " + quoted(librarian_binary().string()) + " " + arguments + " >" +
                              quoted(out_.string()) + " 2>" + quoted(err_.string()) + " </dev/null";
  pid_ = ::fork();
  if (pid_ == 0) {
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
}

BackgroundCommand::~BackgroundCommand() {
  if (!result_ && pid_ > 0) {
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
  }
  std::error_code ignored;
  std::filesystem::remove_all(dir_, ignored);
}

std::optional<CommandResult> BackgroundCommand::wait(double seconds) {
  if (result_ || pid_ <= 0) return result_;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  for (;;) {
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      result_ = CommandResult{WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_file(out_), read_file(err_)};
      return result_;
    }
    if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

void BackgroundCommand::terminate() {
  if (!result_ && pid_ > 0) ::kill(pid_, SIGTERM);
}

void BackgroundCommand::kill() {
  if (result_ || pid_ <= 0) return;
  ::kill(pid_, SIGKILL);
  wait(30.0);
}

std::string BackgroundCommand::stderr_so_far() const { return read_file(err_); }

}  // namespace librarian::testing
