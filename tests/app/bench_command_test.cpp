// `librarian bench` as a user runs it: a baseline written, held to, and a regression caught.

#include "librarian/app/bench_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "support/paths.h"
#include "support/run_command.h"

namespace librarian::app {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using testing::run_librarian;
using testing::TempDir;

nlohmann::json read_json(const std::filesystem::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

int lines_of(const std::filesystem::path& file) {
  std::ifstream in(file);
  int n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

TEST(BenchCommandTest, WritesABaselineHoldsToItAndFailsOnARegression) {
  TempDir dir("bench");
  const auto suites = dir.path() / "suites";
  std::filesystem::create_directories(suites);
  std::ofstream(suites / "reading.yaml") << "episodes:\n  - {kind: read, seeds: 1..1}\n";
  const std::string baseline = (dir.path() / "baseline.json").string();
  const std::string common =
      "bench --suite " + suites.string() + " --baseline " + baseline + " --out " + (dir.path() / "out").string();

  // no baseline yet: said before any episode runs
  const auto none = run_librarian(common);
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_THAT(none.stderr_text, HasSubstr(baseline + ": no baseline here"));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "out" / "reading.jsonl"));

  const auto first = run_librarian(common + " --update-baseline");
  ASSERT_EQ(first.exit_code, 0) << first.stderr_text;
  EXPECT_THAT(first.stdout_text, HasSubstr("| reading.labels_read_fully |"));
  EXPECT_THAT(first.stdout_text, HasSubstr("| 0.5 |"));  // the papers' figure beside it
  const nlohmann::json written = read_json(baseline);
  ASSERT_TRUE(written.contains("figures"));
  EXPECT_EQ(lines_of(dir.path() / "out" / "reading.jsonl"), 1);
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "out" / "table.md"));

  // the same results against it: no regression (--resume runs nothing again)
  const auto same = run_librarian(common + " --resume");
  ASSERT_EQ(same.exit_code, 0) << same.stdout_text << same.stderr_text;
  EXPECT_THAT(same.stdout_text, HasSubstr("bench: no regression"));
  EXPECT_THAT(same.stdout_text, Not(HasSubstr("REGRESSION")));
  EXPECT_EQ(lines_of(dir.path() / "out" / "reading.jsonl"), 1);

  // a baseline that read far faster: this run's OCR time is a regression, and the exit says so
  nlohmann::json faster = written;
  for (nlohmann::json& f : faster["figures"])
    if (f["name"] == "reading.ms_per_label") f["value"] = 0.001;
  std::ofstream(baseline) << faster.dump(2);
  const auto slower = run_librarian(common + " --resume");
  EXPECT_EQ(slower.exit_code, 1);
  EXPECT_THAT(slower.stdout_text, HasSubstr("REGRESSION: rose beyond"));
  EXPECT_THAT(slower.stdout_text, HasSubstr("1 of"));

  const auto unknown = run_librarian(common + " --only grasp");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_THAT(unknown.stderr_text, HasSubstr("--only grasp: no grasp.yaml"));
}

}  // namespace
}  // namespace librarian::app
