#include "librarian/batch/results_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "librarian/common/error.h"
#include "support/paths.h"
#include "support/warning_guard.h"

namespace librarian::batch {
namespace {

using ::testing::HasSubstr;

nlohmann::json row(const std::string& key, int value) { return {{"key", key}, {"value", value}}; }

TEST(ResultsFileTest, RowsAreAppendedWholeAndReadBack) {
  testing::TempDir dir("results_file");
  const auto path = dir.path() / "sub" / "r.jsonl";
  {
    ResultsFile file(path, false);
    file.append(row("a", 1));
    file.append(row("b", 2));
    EXPECT_TRUE(file.contains("a"));
    EXPECT_THROW(file.append(row("a", 3)), InputError);  // never an episode twice
    EXPECT_THROW(file.append(nlohmann::json{{"value", 1}}), InputError);
  }
  const std::vector<nlohmann::json> rows = read_results(path);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1]["value"], 2);
  // without --resume an existing file is not touched
  EXPECT_THAT([&] { ResultsFile again(path, false); }, ::testing::ThrowsMessage<InputError>(HasSubstr("--resume")));
  EXPECT_EQ(read_results(path).size(), 2u);
}

TEST(ResultsFileTest, ResumingCutsATornLastLineAndKeepsTheRest) {
  testing::AllowWarnings expected;  // the torn line is reported
  testing::TempDir dir("results_torn");
  const auto path = dir.path() / "r.jsonl";
  std::ofstream(path) << row("a", 1).dump() << "\n"
                      << R"({"key": "b", "val)";
  EXPECT_THROW(read_results(path), InputError);  // a finished file has no torn line
  {
    ResultsFile file(path, true);
    EXPECT_GT(file.torn_bytes(), 0u);
    ASSERT_EQ(file.rows().size(), 1u);
    EXPECT_FALSE(file.contains("b"));
    file.append(row("b", 2));
  }
  const std::vector<nlohmann::json> rows = read_results(path);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0]["key"], "a");
  EXPECT_EQ(rows[1]["key"], "b");
}

TEST(ResultsFileTest, ALineThatIsNoRowNamesTheFileAndLine) {
  testing::TempDir dir("results_bad");
  const auto path = dir.path() / "r.jsonl";
  std::ofstream(path) << row("a", 1).dump() << "\n[1, 2]\n";
  EXPECT_THAT([&] { ResultsFile file(path, true); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("r.jsonl:2: not a results row")));
  std::ofstream(path) << row("a", 1).dump() << "\n" << row("a", 2).dump() << "\n";
  EXPECT_THAT([&] { ResultsFile file(path, true); }, ::testing::ThrowsMessage<InputError>(HasSubstr("twice")));
}

}  // namespace
}  // namespace librarian::batch
