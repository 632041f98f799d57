#include "librarian/lcc/call_number.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "librarian/lcc/shelf_key.h"

namespace librarian::lcc {
namespace {

using ::testing::HasSubstr;

CallNumber cn(std::string_view text) { return parse_or_throw(text); }
bool before(std::string_view a, std::string_view b) { return compare(cn(a), cn(b)) < 0; }

TEST(CallNumberTest, ParsesEveryPart) {
  const CallNumber n = cn("QA 76.73 .C15 S65 1995 v.3 c.2");
  EXPECT_EQ(n.class_letters, "QA");
  EXPECT_EQ(n.class_integer, 76);
  EXPECT_EQ(n.class_decimal, "73");
  ASSERT_EQ(n.cutters.size(), 2u);
  EXPECT_EQ(n.cutters[0], (Cutter{'C', "15"}));
  EXPECT_EQ(n.cutters[1], (Cutter{'S', "65"}));
  EXPECT_EQ(n.year, "1995");
  ASSERT_EQ(n.extras.size(), 2u);
  EXPECT_EQ(n.extras[0], (ExtraPart{"v", 3}));
  EXPECT_EQ(n.extras[1], (ExtraPart{"c", 2}));
  EXPECT_EQ(n.canonical(), "QA76.73 .C15 S65 1995 v.3 c.2");
  EXPECT_EQ(n.label_lines(), (std::vector<std::string>{"QA", "76.73", ".C15 S65", "1995 v.3 c.2"}));
}

TEST(CallNumberTest, MissingSpacesAndPeriodsAreTolerated) {
  EXPECT_EQ(cn("QA76.73.C15 1995"), cn("QA 76.73 .C15 1995"));
  EXPECT_EQ(cn("QA76.73C15 1995"), cn("QA 76.73 .C15 1995"));
  EXPECT_EQ(cn("qa76.73.c15 1995"), cn("QA 76.73 .C15 1995"));
  EXPECT_EQ(cn("  TJ211 .V35 1992  "), cn("TJ 211 .V35 1992"));
  EXPECT_EQ(cn("QA76.73 .C15S65"), cn("QA76.73 .C15 S65"));
  EXPECT_EQ(cn("QA76 .C15 1995 V.3").extras[0], (ExtraPart{"v", 3}));
}

TEST(CallNumberTest, DateOrOrdinalInTheClassPart) {
  const CallNumber dated = cn("HB3717 1929 .E37 1988");
  EXPECT_EQ(dated.class_date, "1929");
  EXPECT_EQ(dated.year, "1988");
  EXPECT_EQ(cn("KF27 5th .A2").class_date, "5th");
  // without a cutter after it, a lone four-digit number is the year
  EXPECT_EQ(cn("QA76 1995").year, "1995");
  EXPECT_TRUE(cn("QA76 1995").class_date.empty());
  EXPECT_EQ(cn(dated.canonical()), dated);
}

TEST(CallNumberTest, CatalogueVariantsAndPartsAfterTheYear) {
  EXPECT_EQ(cn("KF27 2d .A2").class_date, "2d");                      // LC's own ordinal spelling
  EXPECT_EQ(cn("QA76.73 .C15 1995."), cn("QA76.73 .C15 1995"));       // a closing period
  EXPECT_EQ(cn("QA76 .C15 1995 V3").extras[0], (ExtraPart{"v", 3}));  // after the year: volume 3, not a cutter
  EXPECT_EQ(cn("QA76 1995d").year, "1995d");
  EXPECT_FALSE(parse("QA76 hello world").ok());  // only call-number parts may trail
  EXPECT_THAT(parse("QA76 hello").error.reason, HasSubstr("not a call-number part"));
}

TEST(CallNumberTest, CuttersSortAsDecimalFractions) {
  EXPECT_TRUE(before("QL669.2 .I58", "QL669.2 .I6"));
  EXPECT_TRUE(before("QA1 .L299", "QA1 .L3"));
  EXPECT_TRUE(before("QA1 .L3", "QA1 .L31"));
  EXPECT_TRUE(before("QA1 .A9", "QA1 .B1"));
  EXPECT_EQ(compare(cn("QA1 .C15"), cn("QA1 .C150")), std::strong_ordering::equal);
}

TEST(CallNumberTest, ClassNumbersCompareNumerically) {
  EXPECT_TRUE(before("QA9", "QA10"));
  EXPECT_TRUE(before("QA76", "QA76.5"));
  EXPECT_TRUE(before("QA76.5", "QA76.73"));
  EXPECT_TRUE(before("QA76.73", "QA77"));
  EXPECT_TRUE(before("Q335", "QA1"));
  EXPECT_TRUE(before("QA9999", "QB1"));
}

TEST(CallNumberTest, NothingSortsBeforeSomething) {
  const std::vector<std::string> ordered = {"QA76",
                                            "QA76 .C15",
                                            "QA76 .C15 S65",
                                            "QA76 .C15 S65 1995",
                                            "QA76 .C15 S65 1995 v.1",
                                            "QA76 .C15 S65 1995 v.1 c.2"};
  for (std::size_t i = 0; i + 1 < ordered.size(); ++i) {
    EXPECT_TRUE(before(ordered[i], ordered[i + 1])) << ordered[i] << " < " << ordered[i + 1];
  }
  EXPECT_TRUE(before("HB3717 .E37", "HB3717 1929 .E37"));
}

TEST(CallNumberTest, VolumesCompareNumerically) {
  EXPECT_TRUE(before("QA76 .C15 1995 v.3", "QA76 .C15 1995 v.10"));
  EXPECT_TRUE(before("QA76 .C15 1995 c.2", "QA76 .C15 1995 v.1"));
  EXPECT_TRUE(before("QA76 .C15 1995b", "QA76 .C15 1995c"));
  EXPECT_TRUE(before("QA76 .C15 1995", "QA76 .C15 1995b"));
}

// the call numbers of the papers' Figure 13 (paper 001), in shelf order
TEST(CallNumberTest, PublishedFigure13ExamplesSortInShelfOrder) {
  const std::vector<std::string> shelf = {"Q 335 .W56 1992", "QH 313 .S45 2001", "QL 669.2 .I58 1987",
                                          "TJ 211 .V35 1992", "TJ 211.4 .B87 1992"};
  std::vector<std::string> shuffled = {shelf[3], shelf[0], shelf[4], shelf[2], shelf[1]};
  std::sort(shuffled.begin(), shuffled.end(), [](const std::string& a, const std::string& b) { return before(a, b); });
  EXPECT_EQ(shuffled, shelf);
}

struct Invalid {
  const char* text;
  const char* reason;
  std::size_t position;
};

TEST(CallNumberTest, InvalidInputSaysWhyAndWhere) {
  const Invalid cases[] = {
      {"", "empty call number", 0},
      {"IA 1", "cannot start with I", 0},
      {"WX 12", "cannot start with W", 0},
      {"QABC 1", "more than three class letters", 3},
      {"QA", "expected a class number", 2},
      {"QA 0", "starts with 0", 3},
      {"QA 12345", "over 9999", 3},
      {"QA76 .C1 .D2 .E3 .F4", "more than three cutters", 17},
      {"T1 2I1", "four digits or an ordinal", 3},
      {"QA76 .C15 95", "four digits", 10},
      {"QA76 .C15 1995 .D2", "cannot follow the year", 15},
      {"QA76 .C15 #2", "unexpected character '#'", 10},
      {"12 QA", "expected class letters", 0},
  };
  for (const Invalid& c : cases) {
    const ParseResult result = parse(c.text);
    ASSERT_FALSE(result.ok()) << c.text;
    EXPECT_THAT(result.error.reason, HasSubstr(c.reason)) << c.text;
    EXPECT_EQ(result.error.position, c.position) << c.text << ": " << result.error.reason;
  }
  try {
    parse_or_throw("QA76 .C15 95");
    FAIL();
  } catch (const InvalidCallNumber& e) {
    EXPECT_THAT(e.what(), HasSubstr("'QA76 .C15 95': a year has four digits, got '95' at character 11"));
  }
}

// random call numbers shaped like a real collection's
CallNumber random_call_number(std::mt19937_64& rng) {
  const auto pick = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  const std::string first = "ABCDEFGHJKLMNPQRSTUVZ";
  CallNumber n;
  n.class_letters = std::string(1, first[static_cast<std::size_t>(pick(0, static_cast<int>(first.size()) - 1))]);
  for (int i = pick(0, 2); i > 0; --i) n.class_letters += static_cast<char>('A' + pick(0, 25));
  n.class_integer = pick(1, 9999);
  if (pick(0, 2) == 0) n.class_decimal = std::to_string(pick(1, 999));
  if (pick(0, 9) == 0) n.class_date = std::to_string(pick(1900, 2020));
  const int cutters = n.class_date.empty() ? pick(0, 3) : pick(1, 3);
  for (int i = 0; i < cutters; ++i)
    n.cutters.push_back({static_cast<char>('A' + pick(0, 25)), std::to_string(pick(1, 999))});
  if (pick(0, 3) > 0) n.year = std::to_string(pick(1450, 2026)) + (pick(0, 9) == 0 ? "b" : "");
  for (int i = pick(0, 2) == 0 ? pick(1, 2) : 0; i > 0; --i) n.extras.push_back({pick(0, 1) ? "v" : "c", pick(1, 30)});
  if (!n.class_date.empty() && n.cutters.empty()) n.class_date.clear();
  return n;
}

TEST(CallNumberPropertyTest, ParseOfCanonicalFormIsIdentity) {
  std::mt19937_64 rng(13);
  for (int i = 0; i < 5000; ++i) {
    const CallNumber n = random_call_number(rng);
    const ParseResult back = parse(n.canonical());
    ASSERT_TRUE(back.ok()) << n.canonical() << ": " << back.error.reason;
    EXPECT_EQ(*back.value, n) << n.canonical();
    EXPECT_EQ(back.value->canonical(), n.canonical());
  }
}

TEST(CallNumberPropertyTest, SortByKeyEqualsSortByComparator) {
  std::mt19937_64 rng(14);
  std::vector<CallNumber> numbers;
  for (int i = 0; i < 3000; ++i) numbers.push_back(random_call_number(rng));
  // neighbours that share classes and cutters: the hard cases
  for (int i = 0; i < 1000; ++i) {
    CallNumber n = numbers[static_cast<std::size_t>(i)];
    if (!n.cutters.empty()) n.cutters.back().digits += std::to_string(i % 10);
    n.year = n.year.empty() ? "2001" : "";
    numbers.push_back(n);
  }
  std::vector<CallNumber> by_compare = numbers, by_key = numbers;
  std::stable_sort(by_compare.begin(), by_compare.end(),
                   [](const CallNumber& a, const CallNumber& b) { return compare(a, b) < 0; });
  std::stable_sort(by_key.begin(), by_key.end(),
                   [](const CallNumber& a, const CallNumber& b) { return shelf_key(a) < shelf_key(b); });
  for (std::size_t i = 0; i < numbers.size(); ++i) {
    ASSERT_EQ(compare(by_compare[i], by_key[i]), std::strong_ordering::equal)
        << i << ": " << by_compare[i].canonical() << " vs " << by_key[i].canonical();
  }
  // and the key agrees with the comparator pair by pair, equal keys for equal places
  for (std::size_t i = 0; i + 1 < numbers.size(); ++i) {
    const auto by_cmp = compare(numbers[i], numbers[i + 1]);
    const auto by_bytes = shelf_key(numbers[i]).compare(shelf_key(numbers[i + 1])) <=> 0;
    EXPECT_EQ(by_cmp, by_bytes) << numbers[i].canonical() << " / " << numbers[i + 1].canonical();
  }
}

TEST(CallNumberPropertyTest, SpacingVariantsParseToTheSameNumber) {
  std::mt19937_64 rng(15);
  for (int i = 0; i < 2000; ++i) {
    const CallNumber n = random_call_number(rng);
    std::string squeezed = n.class_letters + " " + std::to_string(n.class_integer);
    if (!n.class_decimal.empty()) squeezed += "." + n.class_decimal;
    if (!n.class_date.empty()) squeezed += " " + n.class_date;
    for (const Cutter& c : n.cutters) squeezed += std::string(".") + c.letter + c.digits;  // no spaces
    if (!n.year.empty()) squeezed += " " + n.year;
    for (const ExtraPart& e : n.extras) squeezed += " " + e.word + "." + std::to_string(*e.number);
    const ParseResult back = parse(squeezed);
    ASSERT_TRUE(back.ok()) << squeezed << ": " << back.error.reason;
    EXPECT_EQ(*back.value, n) << squeezed;
  }
}

}  // namespace
}  // namespace librarian::lcc
