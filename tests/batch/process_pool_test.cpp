#include "librarian/batch/process_pool.h"

#include <gtest/gtest.h>

#include <csignal>
#include <map>

namespace librarian::batch {
namespace {

TEST(ProcessPoolTest, EachProcessEndsAsItsOwnResultAndTheRestGoOn) {
  const std::vector<Command> commands = {{"/bin/sh", "-c", "echo out; echo err >&2; exit 3"},
                                         {"/bin/sh", "-c", "kill -SEGV $$"},
                                         {"/bin/sh", "-c", "sleep 5"},
                                         {"/bin/sh", "-c", "echo done"}};
  std::map<std::size_t, ProcessResult> results;
  run_processes(commands, 2, 0.5, [&](std::size_t i, const ProcessResult& r) { results[i] = r; });
  ASSERT_EQ(results.size(), 4u);
  EXPECT_EQ(results[0].exit_code, 3);
  EXPECT_EQ(results[0].stdout_text, "out\n");
  EXPECT_EQ(results[0].stderr_text, "err\n");
  EXPECT_EQ(results[1].signal, SIGSEGV);  // a crash
  EXPECT_FALSE(results[1].timed_out);
  EXPECT_TRUE(results[2].timed_out);  // a hang, killed at its deadline
  EXPECT_EQ(results[2].signal, SIGKILL);
  EXPECT_LT(results[2].wall_s, 3.0);
  EXPECT_EQ(results[3].stdout_text, "done\n");
}

TEST(ProcessPoolTest, AtMostJobsRunAtOnce) {
  std::vector<Command> commands(4, Command{"/bin/sh", "-c", "sleep 0.3"});
  const auto start = std::chrono::steady_clock::now();
  int done = 0;
  run_processes(commands, 2, 0.0, [&](std::size_t, const ProcessResult&) { ++done; });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(done, 4);
  EXPECT_GT(wall, 0.55);  // two rounds of two
}

TEST(ProcessPoolTest, AStopKillsWhatRunsAndStartsNothingMore) {
  std::vector<Command> commands(3, Command{"/bin/sh", "-c", "sleep 10"});
  std::atomic<bool> stop{true};
  int done = 0;
  run_processes(
      commands, 1, 0.0, [&](std::size_t, const ProcessResult&) { ++done; }, {}, &stop);
  EXPECT_EQ(done, 0);
}

}  // namespace
}  // namespace librarian::batch
