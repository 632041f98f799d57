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

TEST(LccCommandTest, TheRarerFormsSortAndStrictRefusesThem) {
  const std::string codes = "M452 .B42 op.59 1990\nG4364 .C6 1950\nD570.3 77TH .K5\nG4364 .C6 1922 .S3\n";
  std::istringstream in(codes);
  std::ostringstream out, err;
  EXPECT_EQ(sort_call_numbers(in, out, err, false), 0) << err.str();
  EXPECT_EQ(out.str(), "D570.3 77TH .K5\nG4364 .C6 1922 .S3\nG4364 .C6 1950\nM452 .B42 op.59 1990\n");
  std::istringstream strict_in(codes);
  std::ostringstream strict_out, strict_err;
  EXPECT_EQ(sort_call_numbers(strict_in, strict_out, strict_err, true, lcc::Grammar::strict), 0);
  EXPECT_EQ(strict_out.str(), "G4364 .C6 1950\n");
  EXPECT_THAT(strict_err.str(), HasSubstr("line 4: a cutter cannot follow the year at character 16"));

  const auto check = testing::run_librarian("lcc check 'M3.1 .M6 k 331' 'G4364 .C6 1922 S3'");
  EXPECT_EQ(check.exit_code, 0) << check.stderr_text;
  EXPECT_EQ(check.stdout_text, "M3.1 .M6 K.331\nG4364 .C6 1922 .S3\n");
  const auto strict = testing::run_librarian("lcc check --strict 'M3.1 .M6 K.331'");
  EXPECT_EQ(strict.exit_code, 2);
  EXPECT_THAT(strict.stderr_text, HasSubstr("'k' is not a call-number part"));
}

}  // namespace
}  // namespace librarian::app
