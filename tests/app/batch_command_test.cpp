// `librarian batch` and `librarian merge` as a user runs them.

#include "librarian/app/batch_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "support/paths.h"
#include "support/run_command.h"

namespace librarian::app {
namespace {

using testing::BackgroundCommand;
using ::testing::HasSubstr;
using testing::run_librarian;
using testing::TempDir;

std::vector<nlohmann::json> rows_of(const std::filesystem::path& file) {
  std::vector<nlohmann::json> rows;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) rows.push_back(nlohmann::json::parse(line));
  return rows;
}

// the rows by episode, without what depends on the run (wall times, the shard that ran it)
std::map<std::string, nlohmann::json> by_key(const std::vector<nlohmann::json>& rows) {
  std::map<std::string, nlohmann::json> out;
  for (nlohmann::json row : rows) {
    row.erase("wall_s");
    row.erase("shard");
    if (row["result"].is_object() && row["result"].contains("simulation")) {
      row["result"]["simulation"].erase("wall_s");
      row["result"]["simulation"].erase("real_time_factor");
    }
    const std::string key = row["key"];
    EXPECT_FALSE(out.count(key)) << key << " twice";
    out[key] = row;
  }
  return out;
}

TEST(BatchCommandTest, TheSameEpisodesGiveTheSameResultsWhateverTheJobsOrShards) {
  TempDir dir("batch_same");
  const std::string episodes = "batch --episodes 2 --seed 1 --out ";
  const auto one = run_librarian(episodes + (dir.path() / "one.jsonl").string() + " --jobs 1");
  ASSERT_EQ(one.exit_code, 0) << one.stderr_text;
  EXPECT_THAT(one.stdout_text, HasSubstr("| 2 | grasp default |"));
  const auto two = run_librarian(episodes + (dir.path() / "two.jsonl").string() + " --jobs 2");
  ASSERT_EQ(two.exit_code, 0) << two.stderr_text;
  // two shards, the second as a Slurm array's task
  ASSERT_EQ(run_librarian(episodes + (dir.path() / "s0.jsonl").string() + " --shard 0/2").exit_code, 0);
  ASSERT_EQ(run_librarian(episodes + (dir.path() / "s1.jsonl").string(),
                          "SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_MIN=0 SLURM_ARRAY_TASK_COUNT=2")
                .exit_code,
            0);
  EXPECT_EQ(rows_of(dir.path() / "s0.jsonl").size(), 1u);
  EXPECT_EQ(rows_of(dir.path() / "s1.jsonl").front()["shard"], "1/2");
  const auto merged =
      run_librarian("merge " + (dir.path() / "s0.jsonl").string() + " " + (dir.path() / "s1.jsonl").string() +
                    " --out " + (dir.path() / "merged.jsonl").string());
  ASSERT_EQ(merged.exit_code, 0) << merged.stderr_text;
  const auto reference = by_key(rows_of(dir.path() / "one.jsonl"));
  ASSERT_EQ(reference.size(), 2u);
  EXPECT_EQ(by_key(rows_of(dir.path() / "two.jsonl")), reference);
  EXPECT_EQ(by_key(rows_of(dir.path() / "merged.jsonl")), reference);
  for (const auto& [key, row] : reference) {
    EXPECT_TRUE(row["book"].is_string());
    EXPECT_TRUE(row["result"].contains("success")) << key;
  }
}

// a single-node Slurm cluster under `dir`, stopped when this goes
class LocalSlurm {
 public:
  explicit LocalSlurm(const std::filesystem::path& dir) : dir_(dir) {
    const auto started = testing::run_program(script(), "start " + dir_.string());
    ok_ = started.exit_code == 0;
    error_ = started.stderr_text;
  }
  ~LocalSlurm() { testing::run_program(script(), "stop " + dir_.string()); }
  bool ok() const { return ok_; }
  const std::string& error() const { return error_; }
  std::string environment() const { return "SLURM_CONF=" + (dir_ / "slurm.conf").string(); }

 private:
  static std::filesystem::path script() { return testing::source_dir() / "scripts/slurm-local"; }
  std::filesystem::path dir_;
  bool ok_ = false;
  std::string error_;
};

TEST(BatchCommandTest, AFourTaskSlurmArrayMergesToTheBatchRunHere) {
  if (::geteuid() != 0) GTEST_SKIP() << "the single-node Slurm cluster's daemons need root";
  TempDir dir("batch_slurm");
  const LocalSlurm slurm(dir.path() / "slurm");
  ASSERT_TRUE(slurm.ok()) << slurm.error();
  const std::string episodes = "--episodes 4 --seed 1";
  const auto array =
      testing::run_program("sbatch",
                           "--wait --array=0-3 -o " + (dir.path() / "task_%a.log").string() + " " +
                               (testing::source_dir() / "scripts/slurm-batch").string() + " " + LIBRARIAN_BINARY + " " +
                               (dir.path() / "shards").string() + " " + episodes,
                           slurm.environment());
  ASSERT_EQ(array.exit_code, 0) << array.stdout_text << array.stderr_text;
  std::string shards;
  for (int k = 0; k < 4; ++k)
    shards += " " + (dir.path() / "shards" / ("shard_" + std::to_string(k) + ".jsonl")).string();
  const auto merged = run_librarian("merge" + shards + " --out " + (dir.path() / "merged.jsonl").string());
  ASSERT_EQ(merged.exit_code, 0) << merged.stderr_text;
  const auto here = run_librarian("batch " + episodes + " --jobs 2 --out " + (dir.path() / "here.jsonl").string());
  ASSERT_EQ(here.exit_code, 0) << here.stderr_text;
  EXPECT_EQ(by_key(rows_of(dir.path() / "merged.jsonl")), by_key(rows_of(dir.path() / "here.jsonl")));
}

TEST(BatchCommandTest, AKilledBatchIsResumedWithoutRunningAnyEpisodeTwice) {
  TempDir dir("batch_resume");
  const auto out = dir.path() / "r.jsonl";
  const std::string arguments = "batch --kind read --episodes 3 --seed 1 --jobs 1 --out " + out.string();
  {
    BackgroundCommand batch(arguments);
    for (int i = 0; i < 1200 && (!std::filesystem::exists(out) || rows_of(out).empty()); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    batch.kill();  // midway: one row written, one episode in flight
  }
  const std::vector<nlohmann::json> before = rows_of(out);
  ASSERT_GE(before.size(), 1u);
  ASSERT_LT(before.size(), 3u) << "the batch ended before it was killed";
  EXPECT_EQ(run_librarian(arguments).exit_code, 2);  // not overwritten without --resume
  const auto resumed = run_librarian(arguments + " --resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.stderr_text;
  const std::vector<nlohmann::json> after = rows_of(out);
  EXPECT_EQ(after.size(), 3u);
  EXPECT_EQ(by_key(after).size(), 3u);  // each episode once
  EXPECT_EQ(after.front(), before.front());
}

TEST(BatchCommandTest, AnEpisodePastItsTimeoutIsKilledAndTheBatchGoesOn) {
  TempDir dir("batch_timeout");
  const auto out = dir.path() / "t.jsonl";
  const auto result = run_librarian("batch --episodes 2 --seed 1 --timeout 1 --jobs 2 --out " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  const std::vector<nlohmann::json> rows = rows_of(out);
  ASSERT_EQ(rows.size(), 2u);
  for (const nlohmann::json& row : rows) {
    EXPECT_EQ(row["failure"], "timeout");
    EXPECT_FALSE(row["success"].get<bool>());
  }
}

TEST(BatchCommandTest, EachGraspEpisodeRecordsItsVideoNamedInItsRow) {
  TempDir dir("batch_video");
  const auto out = dir.path() / "v.jsonl";
  const auto videos = dir.path() / "videos";
  const auto result =
      run_librarian("batch --episodes 1 --seed 1 --video " + videos.string() + " --out " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  const std::vector<nlohmann::json> rows = rows_of(out);
  ASSERT_EQ(rows.size(), 1u);
  const std::filesystem::path video = videos / "episode_0000_seed_1.mp4";
  EXPECT_EQ(rows[0].value("video", ""), video.string());
  const auto probe = testing::run_program("/usr/bin/ffprobe",
                                          "-v error -select_streams v:0 -count_frames "
                                          "-show_entries stream=codec_name,nb_read_frames -of csv=p=0 " +
                                              video.string());
  ASSERT_EQ(probe.exit_code, 0) << probe.stderr_text;
  EXPECT_THAT(probe.stdout_text, HasSubstr("h264,"));
}

TEST(BatchCommandTest, MergeRefusesShardsWithAnEpisodeMissingOrTwice) {
  TempDir dir("merge_bad");
  const auto write = [&](const std::string& name, const std::vector<int>& indices) {
    std::ofstream f(dir.path() / name);
    for (const int i : indices)
      f << nlohmann::json{{"key", "k" + std::to_string(i)}, {"index", i}, {"episodes", 3}, {"success", true}}.dump()
        << "\n";
    return (dir.path() / name).string();
  };
  const std::string a = write("a.jsonl", {0, 1}), b = write("b.jsonl", {1, 2}), c = write("c.jsonl", {2});
  auto result = run_librarian("merge " + a + " " + b);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.stderr_text, HasSubstr("episode 1 (k1) is in"));
  result = run_librarian("merge " + c);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.stderr_text, HasSubstr("2 of 3 episodes missing"));
  result = run_librarian("merge " + a + " " + c);
  EXPECT_EQ(result.exit_code, 0) << result.stderr_text;
}

TEST(BatchCommandTest, BadBatchesAreUsageErrors) {
  TempDir dir("batch_bad");
  const std::string out = " --out " + (dir.path() / "x.jsonl").string();
  // fetch requests are drawn from a library's catalog: the plain shelf has none
  auto result = run_librarian("batch --kind fetch --episodes 1 --scene " +
                              (testing::source_dir() / "scenes/plain_shelf.yaml").string() + out);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.stderr_text, HasSubstr("need a scene with a library"));
  std::ofstream(dir.path() / "grasps.yaml") << "episodes:\n  - {kind: grasp, seeds: 1..2, search_only: true}\n";
  result = run_librarian("batch --suite " + (dir.path() / "grasps.yaml").string() + out);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.stderr_text, HasSubstr("is for fetch episodes"));
  EXPECT_EQ(run_librarian("batch --out " + (dir.path() / "x.jsonl").string()).exit_code, 2);  // no episodes
  EXPECT_EQ(run_librarian("batch --episodes 2 --shard 2/2" + out).exit_code, 2);
  std::ofstream(dir.path() / "suite.yaml") << "episodes:\n  - {kind: grasp, seeds: 1..2, bookz: 1}\n";
  result = run_librarian("batch --suite " + (dir.path() / "suite.yaml").string() + out);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.stderr_text, HasSubstr("bookz"));
}

}  // namespace
}  // namespace librarian::app
