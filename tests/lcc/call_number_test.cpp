#include "librarian/lcc/call_number.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <random>

#include "librarian/lcc/shelf_key.h"
#include "support/paths.h"

namespace librarian::lcc {
namespace {

using ::testing::HasSubstr;

CallNumber cn(std::string_view text) { return parse_or_throw(text); }
bool before(std::string_view a, std::string_view b) { return compare(cn(a), cn(b)) < 0; }

struct Invalid {
  const char* text;
  const char* reason;
  std::size_t position;
};

// `c.text` is refused by `grammar` with its reason and position
void expect_refused(const Invalid& c, Grammar grammar = Grammar::shelflisting) {
  const ParseResult result = parse(c.text, grammar);
  ASSERT_FALSE(result.ok()) << c.text;
  EXPECT_THAT(result.error.reason, HasSubstr(c.reason)) << c.text;
  EXPECT_EQ(result.error.position, c.position) << c.text << ": " << result.error.reason;
}

// each call number of `ordered` stands before the next
void expect_in_shelf_order(const std::vector<std::string>& ordered) {
  for (std::size_t i = 0; i + 1 < ordered.size(); ++i) {
    EXPECT_TRUE(before(ordered[i], ordered[i + 1])) << ordered[i] << " < " << ordered[i + 1];
  }
}

TEST(CallNumberTest, ParsesEveryPart) {
  const CallNumber n = cn("QA 76.73 .C15 S65 1995 v.3 c.2");
  EXPECT_EQ(n.class_letters, "QA");
  EXPECT_EQ(n.class_integer, 76);
  EXPECT_EQ(n.class_decimal, "73");
  ASSERT_EQ(n.cutters.size(), 2u);
  EXPECT_EQ(n.cutters[0], (Cutter{'C', "15", ""}));
  EXPECT_EQ(n.cutters[1], (Cutter{'S', "65", ""}));
  EXPECT_EQ(n.year, "1995");
  ASSERT_EQ(n.extras.size(), 2u);
  EXPECT_EQ(n.extras[0], (ExtraPart{"v", 3, ""}));
  EXPECT_EQ(n.extras[1], (ExtraPart{"c", 2, ""}));
  EXPECT_EQ(n.canonical(), "QA76.73 .C15 S65 1995 v.3 c.2");
  EXPECT_EQ(n.label_lines(), (std::vector<std::string>{"QA", "76.73", ".C15 S65", "1995 v.3 c.2"}));
}

TEST(CallNumberTest, MissingSpacesAndPeriodsAreTolerated) {
  EXPECT_EQ(cn("QA76.73.C15 1995"), cn("QA 76.73 .C15 1995"));
  EXPECT_EQ(cn("QA76.73C15 1995"), cn("QA 76.73 .C15 1995"));
  EXPECT_EQ(cn("qa76.73.c15 1995"), cn("QA 76.73 .C15 1995"));
  EXPECT_EQ(cn("  TJ211 .V35 1992  "), cn("TJ 211 .V35 1992"));
  EXPECT_EQ(cn("QA76.73 .C15S65"), cn("QA76.73 .C15 S65"));
  EXPECT_EQ(cn("QA76 .C15 1995 V.3").extras[0], (ExtraPart{"v", 3, ""}));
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
  EXPECT_EQ(cn("KF27 2d .A2").class_date, "2d");                          // LC's own ordinal spelling
  EXPECT_EQ(cn("QA76.73 .C15 1995."), cn("QA76.73 .C15 1995"));           // a closing period
  EXPECT_EQ(cn("QA76 .C15 1995 V3").extras[0], (ExtraPart{"v", 3, ""}));  // after the year: volume 3, not a cutter
  EXPECT_EQ(cn("QA76 1995d").year, "1995d");
  EXPECT_FALSE(parse("QA76 hello world").ok());  // only call-number parts may trail
  EXPECT_THAT(parse("QA76 hello").error.reason, HasSubstr("not a call-number part"));
}

// maps: a place cutter, the date of the map's situation, an author cutter (LC's Map
// Cataloging Manual; CSM G 140 for dates)
TEST(CallNumberTest, MapsCarryADateBetweenCutters) {
  const CallNumber map = cn("G4364.C6 1922 .S3");
  ASSERT_EQ(map.cutters.size(), 2u);
  EXPECT_EQ(map.cutters[0], (Cutter{'C', "6", "1922"}));
  EXPECT_EQ(map.cutters[1], (Cutter{'S', "3", ""}));
  EXPECT_TRUE(map.year.empty());
  EXPECT_EQ(map.canonical(), "G4364 .C6 1922 .S3");
  EXPECT_EQ(map.label_lines(), (std::vector<std::string>{"G", "4364", ".C6 1922 .S3", ""}));
  // three cutters, a date after the second, the year after the last; the period may be left out
  const CallNumber three = cn("G3824 .G3 S5 1863 W5 2002");
  EXPECT_EQ(three.canonical(), "G3824 .G3 S5 1863 .W5 2002");
  EXPECT_EQ(three.cutters[1].date, "1863");
  EXPECT_EQ(three.year, "2002");
  EXPECT_EQ(cn(three.canonical()), three);
  // past a date, V, C and T with digits stay volume, copy and tome, as they always were
  EXPECT_EQ(cn("QA76 .C15 1995 V3").extras[0], (ExtraPart{"v", 3, ""}));
  EXPECT_EQ(cn("QA76 .C15 1995 .C3").cutters[1], (Cutter{'C', "3", ""}));
}

// G 100: element by element, nothing before something, numbers (dates) before letters
TEST(CallNumberTest, DatesAmongCuttersFileChronologicallyAndBeforeCutters) {
  const std::vector<std::string> ordered = {
      "G4364 .C6",           "G4364 .C6 1850 .S3", "G4364 .C6 1922", "G4364 .C6 1922 .A2", "G4364 .C6 1922 .S3",
      "G4364 .C6 1922b .A1", "G4364 .C6 1950",     "G4364 .C6 .A2",  "G4364 .C6 .S3 1900", "G4364 .C7 1800 .A1"};
  expect_in_shelf_order(ordered);
}

// ordinals in the class part: LC prints 1st, 2d, 3d, 4th (CSM G 140); catalogues also
// write them in capitals
TEST(CallNumberTest, OrdinalsInTheClassPartInEitherCase) {
  const CallNumber division = cn("D570.3 77TH .K5");
  EXPECT_EQ(division.class_date, "77th");
  EXPECT_EQ(division.canonical(), "D570.3 77th .K5");
  const CallNumber dated = cn("D570.3 32D .H4 2001");
  EXPECT_EQ(dated.class_date, "32d");
  EXPECT_EQ(dated.year, "2001");
  EXPECT_EQ(dated.label_lines(), (std::vector<std::string>{"D", "570.3 32d", ".H4", "2001"}));
  // by the ordinal's number, and all after the class number without one
  const std::vector<std::string> ordered = {"D570.3 .A1", "D570.3 2d .K5", "D570.3 32d .H4 2001", "D570.3 77th .K5",
                                            "D570.3 1917 .A1"};
  expect_in_shelf_order(ordered);
  // a capital a digit follows is a cutter glued to the number, not an ordinal's
  EXPECT_FALSE(parse("T1 2I1").ok());
}

// scores: a composer cutter, then the work's opus or thematic-catalogue number (CSM G 800),
// with or without the edition's date
TEST(CallNumberTest, WorkNumbersOfMusicAfterTheCutter) {
  EXPECT_EQ(cn("M3.1 .M6 K.331").extras[0], (ExtraPart{"k", 331, ""}));
  const CallNumber opus = cn("M452 .B42 op.59 1990");
  EXPECT_EQ(opus.extras[0], (ExtraPart{"op", 59, "1990"}));
  EXPECT_TRUE(opus.year.empty());
  EXPECT_EQ(opus.canonical(), "M452 .B42 op.59 1990");
  EXPECT_EQ(opus.label_lines().back(), "op.59 1990");
  EXPECT_EQ(cn("M1001 .D8 B.64").canonical(), "M1001 .D8 B.64");
  EXPECT_EQ(cn("M23 .S38 d 959").canonical(), "M23 .S38 D.959");
  EXPECT_EQ(cn("M1010 .B3 bwv1007 2001").canonical(), "M1010 .B3 BWV 1007 2001");
  EXPECT_EQ(cn("M452 .B42 1985 op.59").year, "1985");
  // captions by their numbers; a date before the next caption
  const std::vector<std::string> ordered = {"M452 .B42 op.18",      "M452 .B42 op.59",      "M452 .B42 op.59 1990",
                                            "M452 .B42 op.59 2001", "M452 .B42 op.59 no.1", "M452 .B42 op.59 no.2",
                                            "M452 .B42 op.130"};
  expect_in_shelf_order(ordered);
  for (const auto& text : {"M452 .B42 op.59 1990", "M3.1 .M6 K.331 1985 v.2", "M1010 .B3 BWV 1007"}) {
    EXPECT_EQ(cn(cn(text).canonical()), cn(text)) << text;
  }
}

// G 615: a volume's or part's date follows its caption; a date's letter in either case
TEST(CallNumberTest, DatesAfterCaptionsAndLettersOnDates) {
  EXPECT_EQ(cn("QA76 .C15 v.3 1995").extras[0], (ExtraPart{"v", 3, "1995"}));
  EXPECT_EQ(cn("QA76 .C15 1995B").year, "1995b");
  EXPECT_EQ(cn("QA76 .C15 1995B.64").extras[0], (ExtraPart{"b", 64, ""}));
  EXPECT_TRUE(before("QA76 .C15 v.3", "QA76 .C15 v.3 1995"));
  EXPECT_TRUE(before("QA76 .C15 v.3 1995", "QA76 .C15 v.3 c.2"));
}

// G 615: volumes and issues bound together, ranges of dates, captions in other languages
TEST(CallNumberTest, RangesAndCaptionsOfVolumesAndIssues) {
  const CallNumber bound = cn("PN1993.5 .L3 S78 V.1-2 2004-2005");
  ASSERT_EQ(bound.extras.size(), 1u);
  EXPECT_EQ(bound.extras[0].number, 1);
  EXPECT_EQ(bound.extras[0].through, 2);
  EXPECT_EQ(bound.extras[0].date, "2004-2005");
  EXPECT_EQ(bound.canonical(), "PN1993.5 .L3 S78 v.1-2 2004-2005");
  EXPECT_EQ(cn("Z7511 .N33 1968-1971").year, "1968-1971");
  EXPECT_EQ(cn("ML118 .R574 V.6/10 1972/76").canonical(), "ML118 .R574 v.6-10 1972/76");
  EXPECT_EQ(cn("LB2305 .A2 vol. 33, no. 4").canonical(), "LB2305 .A2 vol.33 no.4");
  EXPECT_EQ(cn("B3279 .H9 1950 Bd. 39").extras[0], (ExtraPart{"bd", 39, ""}));
  EXPECT_EQ(cn("QA76.76.C672 B367 2001eb").year, "2001eb");
  EXPECT_EQ(cn("G3824 .G3 G4 S9 .M2").cutters.size(), 4u);
  // a volume before the volumes it begins a range of; ranges by their last volume
  const std::vector<std::string> ordered = {"QA76 .C15 v.1", "QA76 .C15 v.1-2",         "QA76 .C15 v.1-10",
                                            "QA76 .C15 v.2", "QA76 .C15 v.2 1999-2000", "QA76 .C15 v.2 2001"};
  expect_in_shelf_order(ordered);
  // a comma ends a part only before a space; a list of volumes is a holding, not a call number
  EXPECT_FALSE(parse("HV71 .P5 v.5,7,9").ok());
}

// orders that library software publishes in its tests for these forms (solrmarc's
// University of Chicago maps, ordinals and Dvorak lists; Princeton's lcsort; Stanford's volumes)
TEST(CallNumberTest, PublishedShelfOrdersOfTheRarerForms) {
  const std::vector<std::vector<std::string>> lists = {
      {"G3804.N4E73 1935 .N4", "G3804.N4E73 1935 .N41", "G3804.N4E73 1935 .N42", "G3804.N4E73 1990 .U5",
       "G3804.N4E74 1930z .G4", "G3804.N4G4 1995 .N4", "G3804.N4G4 1998 .N4", "G3804.N4G4 2009 .N493"},
      {"D570.3 28TH.M3", "D570.3 28TH.P7", "D570.3 42D.C66 1994", "D570.3 90TH.S2413 2014", "D570.32 135TH.G5 1920",
       "D570.32 306TH.H5", "D570.33 369TH.L5", "D570.33 369TH.L7", "D570.33 369TH.N456 2009"},
      {"M452.D98 B.17", "M452.D98 B.18", "M452.D98 B.37 1989", "M452.D98 B.45 1958B", "M452.D98 B.57 1956B",
       "M452.D98 B.75 1955", "M452.D98 B.92 1955B", "M452.D98 B.120 1951", "M452.D98 B.121, 1900",
       "M452.D98 B.121 1955"},
      {"JX 33 .A5 1968 .I31", "JX 33 .A5 1968 .I4", "JX 33 .A5 1969 .I31"},
      {"M3 G32 1927q vol. 4", "M3 G32 1934q vol. 7", "M3 .G32 1951q vol. 3", "M3 .G32 1966q vol. 2", "M3 .G32 1972q"},
      {"HQ1101 .D54 v.3 no.3", "HQ1101 .D54 v.3 no.10", "HQ1101 .D54 v.11 no.1"},
      {"B8.14 L3 V.1", "B8.14 L3 V.1 Suppl", "B8.14 L3 V.2", "B8.14 L3 V.2 1947", "B8.14 L3 V.2 1953", "B8.14 L3 V.3",
       "B8.14 L3 V.3 1947", "B8.14 L3 V.4"},
      {"hd205 1974.m3", "hd205 1974.m83", "hd205 1974 .s74"},
  };
  for (const std::vector<std::string>& list : lists) {
    for (std::size_t i = 0; i + 1 < list.size(); ++i) {
      EXPECT_TRUE(before(list[i], list[i + 1])) << list[i] << " < " << list[i + 1];
      EXPECT_LT(shelf_key(cn(list[i])), shelf_key(cn(list[i + 1]))) << list[i] << " < " << list[i + 1];
    }
  }
}

TEST(CallNumberTest, CallNumbersOfRealCataloguesParseAndKeepTheirPlace) {
  std::ifstream file(testing::source_dir() / "tests/lcc/catalogue_call_numbers.txt");
  ASSERT_TRUE(file) << "tests/lcc/catalogue_call_numbers.txt";
  std::vector<CallNumber> numbers;
  for (std::string line; std::getline(file, line);) {
    if (line.empty() || line.front() == '#') continue;
    const ParseResult parsed = parse(line);
    ASSERT_TRUE(parsed.ok()) << line << ": " << parsed.error.reason << " at " << parsed.error.position;
    EXPECT_EQ(cn(parsed.value->canonical()), *parsed.value) << line << " -> " << parsed.value->canonical();
    numbers.push_back(*parsed.value);
  }
  EXPECT_GT(numbers.size(), 300u);
  for (const CallNumber& a : numbers) {
    for (const CallNumber& b : numbers) {
      ASSERT_EQ(compare(a, b), shelf_key(a).compare(shelf_key(b)) <=> 0) << a.canonical() << " / " << b.canonical();
    }
  }
}

TEST(CallNumberTest, TheStrictGrammarKeepsToTheCommonForm) {
  const Invalid cases[] = {
      {"G4364 .C6 1922 .S3", "cannot follow the year", 15},
      {"D570.3 77TH .K5", "four digits or an ordinal", 7},
      {"M3.1 .M6 K.331", "'k' is not a call-number part", 9},
      {"M452 .B42 op.59", "'op' is not a call-number part", 10},
      {"QA76 .C15 v.3 1995", "unexpected number 1995", 14},
      {"QA76 .C1 .D2 .E3 .F4", "more than three cutters", 17},
      {"Z7511 .N33 1968-1971", "unexpected character '-'", 15},
      {"QA76 .C15 2001eb", "a year may end in one letter, got 'eb'", 14},
  };
  for (const Invalid& c : cases) {
    expect_refused(c, Grammar::strict);
    EXPECT_TRUE(parse(c.text).ok()) << c.text;
  }
  EXPECT_EQ(parse_or_throw("QA76.73 .C15 S65 1995 v.3", Grammar::strict), cn("QA76.73 .C15 S65 1995 v.3"));
  EXPECT_EQ(parse_or_throw("KF27 5th .A2", Grammar::strict).class_date, "5th");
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
  expect_in_shelf_order(ordered);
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

TEST(CallNumberTest, InvalidInputSaysWhyAndWhere) {
  const Invalid cases[] = {
      {"", "empty call number", 0},
      {"IA 1", "cannot start with I", 0},
      {"WX 12", "cannot start with W", 0},
      {"QABC 1", "more than three class letters", 3},
      {"QA", "expected a class number", 2},
      {"QA 0", "starts with 0", 3},
      {"QA 12345", "over 9999", 3},
      {"QA76 .C1 .D2 .E3 .F4 .G5", "more than four cutters", 21},
      {"T1 2I1", "four digits or an ordinal", 3},
      {"QA76 .C15 95", "four digits", 10},
      {"QA76 .C15 v.3 .D2", "cannot follow v", 14},
      {"M1 .B2 op.", "needs its number", 7},
      {"M1 .B2 op.12 95", "has four digits", 13},
      {"M1 .B2 op.12 1990 2001", "unexpected number 2001", 18},
      {"G4364 .C6 1922 .S3 .T4 .U5 .V6", "more than four cutters", 27},
      {"QA76 .C15 1995abc", "a year may end in two letters, got 'abc'", 14},
      {"QA76 hello", "not a call-number part", 5},
      {"QA76 1922 1999 C61", "needs a cutter after it", 5},  // C61 after a year is copy 61
      {"QA76 .C15 #2", "unexpected character '#'", 10},
      {"12 QA", "expected class letters", 0},
  };
  for (const Invalid& c : cases) expect_refused(c);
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
    n.cutters.push_back({static_cast<char>('A' + pick(0, 25)), std::to_string(pick(1, 999)), ""});
  if (pick(0, 3) > 0) n.year = std::to_string(pick(1450, 2026)) + (pick(0, 9) == 0 ? "b" : "");
  for (int i = pick(0, 2) == 0 ? pick(1, 2) : 0; i > 0; --i)
    n.extras.push_back({pick(0, 1) ? "v" : "c", pick(1, 30), ""});
  if (!n.class_date.empty() && n.cutters.empty()) n.class_date.clear();
  return n;
}

// the same, with the rarer forms mixed in: dates between cutters, ordinals, work numbers and
// dates after captions
CallNumber random_shelflisting_number(std::mt19937_64& rng) {
  const auto pick = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  CallNumber n = random_call_number(rng);
  for (std::size_t i = 0; i + 1 < n.cutters.size(); ++i) {
    if (pick(0, 2) == 0) n.cutters[i].date = std::to_string(pick(1600, 2026)) + (pick(0, 9) == 0 ? "a" : "");
  }
  if (!n.cutters.empty() && pick(0, 5) == 0) n.class_date = std::to_string(pick(1, 120)) + (pick(0, 1) ? "th" : "d");
  if (!n.cutters.empty() && pick(0, 3) == 0) {
    constexpr const char* kWorks[] = {"op", "k", "b", "d", "bwv"};
    ExtraPart work{kWorks[pick(0, 4)], pick(1, 1200), pick(0, 1) ? std::to_string(pick(1700, 2026)) : ""};
    n.extras.insert(n.extras.begin(), work);
  }
  if (!n.extras.empty() && !n.extras.back().number) n.extras.back().number = 1;
  if (!n.extras.empty() && n.extras.back().date.empty() && pick(0, 4) == 0) n.extras.back().date = "2001";
  return n;
}

// the order before the forms of maps and music: cutters, then the year, then the captions
std::strong_ordering order_of_the_common_form(const CallNumber& a, const CallNumber& b) {
  const auto text = [](std::string_view x, std::string_view y) { return x.compare(y) <=> 0; };
  const auto trimmed = [](std::string d) {
    while (!d.empty() && d.back() == '0') d.pop_back();
    return d;
  };
  const auto date = [](const std::string& x, const std::string& y) {
    if (x.empty() || y.empty()) return !x.empty() <=> !y.empty();
    const long nx = std::stol(x), ny = std::stol(y);
    return nx != ny ? nx <=> ny : x.compare(y) <=> 0;
  };
  if (auto c = text(a.class_letters, b.class_letters); c != 0) return c;
  if (a.class_integer != b.class_integer) return a.class_integer <=> b.class_integer;
  if (auto c = text(trimmed(a.class_decimal), trimmed(b.class_decimal)); c != 0) return c;
  if (auto c = date(a.class_date, b.class_date); c != 0) return c;
  for (std::size_t i = 0; i < 3; ++i) {
    const bool has_a = i < a.cutters.size(), has_b = i < b.cutters.size();
    if (!has_a || !has_b) {
      if (has_a != has_b) return has_a <=> has_b;
      break;
    }
    if (a.cutters[i].letter != b.cutters[i].letter) return a.cutters[i].letter <=> b.cutters[i].letter;
    if (auto c = text(trimmed(a.cutters[i].digits), trimmed(b.cutters[i].digits)); c != 0) return c;
  }
  if (auto c = date(a.year, b.year); c != 0) return c;
  for (std::size_t i = 0; i < std::min(a.extras.size(), b.extras.size()); ++i) {
    if (auto c = text(a.extras[i].word, b.extras[i].word); c != 0) return c;
    const long na = a.extras[i].number.value_or(-1), nb = b.extras[i].number.value_or(-1);
    if (na != nb) return na <=> nb;
  }
  return a.extras.size() <=> b.extras.size();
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

TEST(CallNumberPropertyTest, TheCommonFormKeepsTheOrderItHad) {
  std::mt19937_64 rng(16);
  std::vector<CallNumber> numbers;
  for (int i = 0; i < 3000; ++i) numbers.push_back(random_call_number(rng));
  for (int i = 0; i < 1000; ++i) {
    CallNumber n = numbers[static_cast<std::size_t>(i)];
    if (!n.cutters.empty()) n.cutters.pop_back();
    if (n.cutters.empty()) n.class_date.clear();  // a class date needs a cutter after it
    n.year = n.year.empty() ? "1990" : "";
    numbers.push_back(n);
  }
  std::shuffle(numbers.begin(), numbers.end(), rng);
  for (std::size_t i = 0; i + 1 < numbers.size(); ++i) {
    const CallNumber strict = parse_or_throw(numbers[i].canonical(), Grammar::strict);
    EXPECT_EQ(strict, numbers[i]) << numbers[i].canonical();
    EXPECT_EQ(compare(numbers[i], numbers[i + 1]), order_of_the_common_form(numbers[i], numbers[i + 1]))
        << numbers[i].canonical() << " / " << numbers[i + 1].canonical();
  }
}

TEST(CallNumberPropertyTest, ShelflistingFormsRoundTripAndKeysAgreeWithTheOrder) {
  std::mt19937_64 rng(17);
  std::vector<CallNumber> numbers;
  for (int i = 0; i < 4000; ++i) {
    const CallNumber n = random_shelflisting_number(rng);
    const ParseResult back = parse(n.canonical());
    ASSERT_TRUE(back.ok()) << n.canonical() << ": " << back.error.reason;
    EXPECT_EQ(*back.value, n) << n.canonical();
    numbers.push_back(n);
  }
  // neighbours that differ in one date or caption only
  for (int i = 0; i < 1500; ++i) {
    CallNumber n = numbers[static_cast<std::size_t>(i)];
    if (n.cutters.size() > 1) n.cutters.front().date = n.cutters.front().date.empty() ? "1922" : "";
    if (!n.extras.empty()) n.extras.front().date = n.extras.front().date.empty() ? "1922" : "";
    numbers.push_back(n);
  }
  std::shuffle(numbers.begin(), numbers.end(), rng);
  for (std::size_t i = 0; i + 1 < numbers.size(); ++i) {
    const auto by_order = compare(numbers[i], numbers[i + 1]);
    const auto by_bytes = shelf_key(numbers[i]).compare(shelf_key(numbers[i + 1])) <=> 0;
    EXPECT_EQ(by_order, by_bytes) << numbers[i].canonical() << " / " << numbers[i + 1].canonical();
    EXPECT_EQ(compare(numbers[i + 1], numbers[i]), 0 <=> by_order);
  }
}

// text made of the parts catalogues write, in any order and spacing: whatever parses prints
// a canonical form that parses back to it, and its key files where the order puts it
TEST(CallNumberPropertyTest, AnyAcceptedMixOfPartsRoundTrips) {
  const std::vector<std::string> classes = {"G4364", "M452", "D570.3", "QA76.73", "HB3717"};
  const std::vector<std::string> parts = {
      ".C6",  "C61",      "1922",  "1922b", "2001eb", ".S3",    "S3",  "op.59", "OP. 5", "K.331",     "k 12",
      "B.64", "BWV 1007", "D.759", "S.814", "v.1-2",  "V.6/10", "v.3", "c.2",   "no.4",  "1968-1971", "1972/76",
      "77th", "2d",       "32D",   ",",     "Bd. 3",  "suppl.", "T2",  "V3",    ".A1",   "A12"};
  std::mt19937_64 rng(18);
  const auto pick = [&](std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng); };
  std::vector<CallNumber> accepted;
  for (int i = 0; i < 30000; ++i) {
    std::string text = classes[pick(classes.size())];
    for (std::size_t k = pick(6) + 1; k > 0; --k) text += (pick(4) ? " " : "") + parts[pick(parts.size())];
    const ParseResult parsed = parse(text);
    if (!parsed.ok()) {
      EXPECT_LE(parsed.error.position, text.size()) << text;
      continue;
    }
    const ParseResult back = parse(parsed.value->canonical());
    ASSERT_TRUE(back.ok()) << text << " -> " << parsed.value->canonical() << ": " << back.error.reason;
    EXPECT_EQ(*back.value, *parsed.value) << text << " -> " << parsed.value->canonical();
    if (accepted.size() < 1500) accepted.push_back(*parsed.value);
  }
  EXPECT_GT(accepted.size(), 1000u);
  for (std::size_t i = 0; i + 1 < accepted.size(); ++i) {
    EXPECT_EQ(compare(accepted[i], accepted[i + 1]), shelf_key(accepted[i]).compare(shelf_key(accepted[i + 1])) <=> 0)
        << accepted[i].canonical() << " / " << accepted[i + 1].canonical();
  }
}

}  // namespace
}  // namespace librarian::lcc
