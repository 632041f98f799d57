#include "librarian/batch/process_pool.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "librarian/common/error.h"

extern char** environ;

namespace librarian::batch {
namespace {

using Clock = std::chrono::steady_clock;

// one running process and where its output goes
struct Running {
  std::size_t index = 0;
  Clock::time_point start;
  std::filesystem::path out, err;
};

std::string take_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  std::error_code ignored;
  std::filesystem::remove(path, ignored);
  return text.str();
}

pid_t start(const Command& command, const Running& r) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, r.out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, r.err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<char*> argv;
  for (const std::string& a : command) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int error = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0) throw RuntimeError("cannot start " + command[0] + ": " + std::strerror(error));
  return pid;
}

}  // namespace

void run_processes(const std::vector<Command>& commands, int jobs, double timeout_s,
                   const std::function<void(std::size_t, const ProcessResult&)>& on_done,
                   const std::function<void()>& on_wait, const std::atomic<bool>* stop) {
  if (jobs < 1) throw InputError("--jobs must be at least 1");
  const std::filesystem::path scratch =
      std::filesystem::temp_directory_path() / ("librarian_batch_" + std::to_string(::getpid()));
  std::filesystem::create_directories(scratch);
  std::map<pid_t, Running> running;
  std::set<pid_t> killed;
  std::size_t next = 0;
  auto last_wait = Clock::now();
  while (next < commands.size() || !running.empty()) {
    if (stop && stop->load()) {
      for (const auto& [p, r] : running) ::kill(p, SIGKILL);
      for (const auto& [p, r] : running) ::waitpid(p, nullptr, 0);
      break;
    }
    while (next < commands.size() && static_cast<int>(running.size()) < jobs) {
      Running r{next, Clock::now(), scratch / (std::to_string(next) + ".out"),
                scratch / (std::to_string(next) + ".err")};
      running.emplace(start(commands[next], r), r);
      ++next;
    }
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    if (pid > 0 && running.count(pid)) {
      const Running r = running.at(pid);
      running.erase(pid);
      ProcessResult result;
      result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      result.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
      result.timed_out = killed.erase(pid) > 0;
      result.wall_s = std::chrono::duration<double>(Clock::now() - r.start).count();
      result.stdout_text = take_file(r.out);
      result.stderr_text = take_file(r.err);
      on_done(r.index, result);
      continue;
    }
    // the deadlines
    for (const auto& [p, r] : running) {
      if (timeout_s > 0.0 && !killed.count(p) &&
          std::chrono::duration<double>(Clock::now() - r.start).count() > timeout_s) {
        ::kill(p, SIGKILL);
        killed.insert(p);
      }
    }
    if (on_wait && Clock::now() - last_wait > std::chrono::seconds(1)) {
      on_wait();
      last_wait = Clock::now();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::error_code ignored;
  std::filesystem::remove_all(scratch, ignored);
}

}  // namespace librarian::batch
