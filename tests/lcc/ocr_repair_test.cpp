#include "librarian/lcc/ocr_repair.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace librarian::lcc {
namespace {

bool contains(const std::vector<RepairCandidate>& candidates, std::string_view canonical) {
  return std::any_of(candidates.begin(), candidates.end(),
                     [&](const RepairCandidate& c) { return c.number.canonical() == canonical; });
}

TEST(OcrRepairTest, AValidReadingIsItsOwnBestRepair) {
  const auto candidates = repair_ocr("QL 669.2 .I58 1987");
  ASSERT_FALSE(candidates.empty());
  EXPECT_EQ(candidates[0].number.canonical(), "QL669.2 .I58 1987");
  EXPECT_EQ(candidates[0].changes, 0);
  EXPECT_DOUBLE_EQ(candidates[0].cost, 0.0);
}

// the papers' Figure 13 misreads
TEST(OcrRepairTest, UnreadableYearDigitBecomesAPlausibleYear) {
  const auto candidates = repair_ocr("QL 669.2 .I58 _987");
  ASSERT_FALSE(candidates.empty());
  EXPECT_EQ(candidates[0].number.canonical(), "QL669.2 .I58 1987");
}

TEST(OcrRepairTest, LetterDigitConfusionsAreUndone) {
  RepairOptions options;
  options.max_candidates = 40;
  const auto candidates = repair_ocr("T_ 2I1 .V35 1992", {}, options);
  EXPECT_TRUE(contains(candidates, "TJ211 .V35 1992"));
  // "2I1" is 211 misread, not class number 2 with a cutter I1
  ASSERT_FALSE(candidates.empty());
  EXPECT_EQ(candidates[0].number.class_integer, 211) << candidates[0].text;
}

TEST(OcrRepairTest, EngineAlternativesRankTheRightReadingFirst) {
  std::vector<std::vector<CharacterChoice>> choices(16);
  choices[1] = {{'J', 0.6}, {'I', 0.3}, {'L', 0.1}};  // what the engine saw at the '_'
  const auto candidates = repair_ocr("T_ 2I1 .V35 1992", choices);
  ASSERT_FALSE(candidates.empty());
  EXPECT_EQ(candidates[0].number.canonical(), "TJ211 .V35 1992");
  EXPECT_EQ(candidates[0].changes, 2);
}

TEST(OcrRepairTest, EveryFigure13MisreadHasTheTrueCallNumberAmongItsRepairs) {
  RepairOptions options;
  options.max_candidates = 400;
  const std::pair<const char*, const char*> misreads[] = {
      {"QL 669.2 .I58 _987", "QL669.2 .I58 1987"}, {"T_ 2I1 .V35 1992", "TJ211 .V35 1992"},
      {"Q 33_ ._56 1992", "Q335 .W56 1992"},       {"QH 313 ._45 2001", "QH313 .S45 2001"},
      {"TJ 2I_.4 .B87 1992", "TJ211.4 .B87 1992"},
  };
  for (const auto& [read, truth] : misreads) {
    const auto candidates = repair_ocr(read, {}, options);
    EXPECT_TRUE(contains(candidates, truth)) << read << " should repair to " << truth;
    for (std::size_t i = 1; i < candidates.size(); ++i) EXPECT_LE(candidates[i - 1].cost, candidates[i].cost);
  }
}

TEST(OcrRepairTest, RepairsDearerThanTheBoundAreNotSearched) {
  // every repair must fill the unreadable digit, at 2.5
  RepairOptions options;
  options.max_cost = 2.5;
  const auto within = repair_ocr("QL 669.2 .I58 _987", {}, options);
  ASSERT_FALSE(within.empty());
  EXPECT_EQ(within[0].number.canonical(), "QL669.2 .I58 1987");
  options.max_cost = 2.4;
  EXPECT_TRUE(repair_ocr("QL 669.2 .I58 _987", {}, options).empty());
}

// the grammar repairs the rarer forms as it repairs the common one (docs/call_numbers.md)
TEST(OcrRepairTest, TheRarerFormsAreRepairedToo) {
  const std::pair<const char*, const char*> misreads[] = {
      {"G4364 .C6 l922 .S3", "G4364 .C6 1922 .S3"},      // a map's date between its cutters
      {"M452 .B42 op.S9 1990", "M452 .B42 op.59 1990"},  // an opus number
      {"M3.1 .M6 K.33I", "M3.1 .M6 K.331"},              // a Koechel number
      {"D570.3 77th .KS", "D570.3 77th .K5"},            // a cutter after an ordinal
  };
  for (const auto& [read, truth] : misreads) {
    const std::vector<RepairCandidate> candidates = repair_ocr(read);
    ASSERT_FALSE(candidates.empty()) << read;
    EXPECT_EQ(candidates.front().number.canonical(), truth) << read;
  }
  // a clean reading of a rarer form stands, at the prior of its form
  const std::vector<RepairCandidate> map = repair_ocr("G4364 .C6 1922 .S3");
  ASSERT_FALSE(map.empty());
  EXPECT_EQ(map.front().number.canonical(), "G4364 .C6 1922 .S3");
  EXPECT_DOUBLE_EQ(map.front().cost, RepairOptions{}.rare_form_cost);
  // an implausible date between cutters loses to the common form one confusion away
  // (G949 read 6949, its period lost)
  const std::vector<RepairCandidate> misread = repair_ocr("PC6500 .Z4 6949 .O67 1996");
  ASSERT_FALSE(misread.empty());
  EXPECT_EQ(misread.front().number.canonical(), "PC6500 .Z4 G949 O67 1996");
  // a work number past its catalogue's end costs as an implausible year does
  const std::vector<RepairCandidate> schmieder = repair_ocr("PC6134.5 .X8 X5 s.1977");
  ASSERT_FALSE(schmieder.empty());
  EXPECT_GE(schmieder.front().cost, RepairOptions{}.rare_form_cost + RepairOptions{}.implausible_year_cost);
}

TEST(OcrRepairTest, NothingValidNearbyGivesNoCandidates) {
  EXPECT_TRUE(repair_ocr("#### %%%").empty());
  EXPECT_TRUE(repair_ocr("").empty());
}

}  // namespace
}  // namespace librarian::lcc
