#pragma once
/// @file
/// Runs commands as separate processes, a few at a time, each with a deadline: a crash or a
/// hang of one is its own result, never the pool's.

#include <atomic>
#include <functional>
#include <string>
#include <vector>

namespace librarian::batch {

/// How one process ended.
struct ProcessResult {
  int exit_code = -1;      ///< its exit status, or -1 when a signal ended it
  int signal = 0;          ///< the signal that ended it (SIGKILL after a timeout), 0 for none
  bool timed_out = false;  ///< killed at its deadline
  double wall_s = 0.0;     ///< s, from start to end
  std::string stdout_text;
  std::string stderr_text;
};

/// A command: the program and its arguments, run without a shell.
using Command = std::vector<std::string>;

/// Runs `commands`, at most `jobs` at once, each killed (SIGKILL) after `timeout_s` seconds
/// of wall time (0: never). `on_done(i, result)` is called on the caller's thread as each
/// ends, in the order they end; `on_wait()` about once a second while none ends (progress).
/// Once `stop` is set, nothing more starts and those running are killed (their results are
/// not reported). @throws RuntimeError when a process cannot be started.
void run_processes(const std::vector<Command>& commands, int jobs, double timeout_s,
                   const std::function<void(std::size_t, const ProcessResult&)>& on_done,
                   const std::function<void()>& on_wait = {}, const std::atomic<bool>* stop = nullptr);

}  // namespace librarian::batch
