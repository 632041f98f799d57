#include "librarian/app/lcc_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "support/paths.h"
#include "support/run_command.h"

namespace librarian::app {
namespace {

using ::testing::HasSubstr;

TEST(LccCommandTest, SortsInShelfOrderAndStablyForEqualOnes) {
  std::istringstream in(
      "TJ 211.4 .B87 1992\nQA76.73.C15 1995\nQ 335 .W56 1992\n\nQA 76.73 .C15 1995\nQL 669.2 .I58 1987\n");
  std::ostringstream out, err;
  EXPECT_EQ(sort_call_numbers(in, out, err, false), 0);
  EXPECT_EQ(out.str(),
            "Q 335 .W56 1992\nQA76.73.C15 1995\nQA 76.73 .C15 1995\nQL 669.2 .I58 1987\nTJ 211.4 .B87 1992\n");
  EXPECT_EQ(err.str(), "");
}

TEST(LccCommandTest, InvalidLinesAreReportedWithTheirNumber) {
  std::istringstream in("QA76\nIA 1\nQB12\nQA 0\n");
  std::ostringstream out, err;
  EXPECT_EQ(sort_call_numbers(in, out, err, false), 2);
  EXPECT_THAT(err.str(), HasSubstr("line 2: class letters cannot start with I"));
  EXPECT_THAT(err.str(), HasSubstr("line 4: class number starts with 0"));
  EXPECT_EQ(out.str(), "QA76\nQB12\n");
  std::istringstream again("QA76\nIA 1\n");
  std::ostringstream out2, err2;
  EXPECT_EQ(sort_call_numbers(again, out2, err2, true), 0);
}

TEST(LccCommandTest, CommandLineSortCheckAndKey) {
  testing::TempDir dir("lcc");
  const auto input = dir.path() / "codes.txt";
  std::ofstream(input) << "QA1 .L31\nQA1 .L3\nQA1 .L299\nQL669.2 .I6\nQL669.2 .I58\n";
  const auto sorted = testing::run_librarian("lcc sort", "", input.string());
  EXPECT_EQ(sorted.exit_code, 0) << sorted.stderr_text;
  EXPECT_EQ(sorted.stdout_text, "QA1 .L299\nQA1 .L3\nQA1 .L31\nQL669.2 .I58\nQL669.2 .I6\n");

  const auto check = testing::run_librarian("lcc check 'qa76.73.c15 1995' 'IA 1'");
  EXPECT_EQ(check.exit_code, 2);
  EXPECT_EQ(check.stdout_text, "QA76.73 .C15 1995\n");
  EXPECT_THAT(check.stderr_text, HasSubstr("IA 1: error: class letters cannot start with I at character 1"));

  const auto a = testing::run_librarian("lcc key 'QA1 .L299'");
  const auto b = testing::run_librarian("lcc key 'QA1 .L3'");
  EXPECT_EQ(a.exit_code, 0);
  EXPECT_LT(a.stdout_text, b.stdout_text);
  const auto bad = testing::run_librarian("lcc key 'QA'");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.stderr_text, HasSubstr("expected a class number"));
}

}  // namespace
}  // namespace librarian::app
