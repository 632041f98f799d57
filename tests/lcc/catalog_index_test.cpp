#include "librarian/lcc/catalog_index.h"

#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

#include "librarian/common/error.h"

namespace librarian::lcc {
namespace {

const CatalogIndex kCatalog({"QA76.73 .C15 1995", "QA76.73 .C153 1995", "PC6500 .G306 1972", "PQ548 .C764 1981 v.1",
                             "PQ548 .C764 1981 v.2", "QA76.73 .C15 1995"});

TEST(CatalogIndexTest, DuplicatesAreKeptOnce) { EXPECT_EQ(kCatalog.size(), 5u); }

TEST(CatalogIndexTest, AnExactReadingMatchesWhateverItsSpacing) {
  const auto match = kCatalog.match("PC 6500 .G306 1972");
  ASSERT_TRUE(match);
  EXPECT_EQ(match->call_number, "PC6500 .G306 1972");
  EXPECT_DOUBLE_EQ(match->cost, 0.0);
}

TEST(CatalogIndexTest, CommonConfusionsAreCheap) {
  // a dotted zero read as 6 twice, and G read as 6
  const auto match = kCatalog.match("PC6560 .6306 1972");
  ASSERT_TRUE(match);
  EXPECT_EQ(match->call_number, "PC6500 .G306 1972");
  EXPECT_DOUBLE_EQ(match->cost, 1.0);
  EXPECT_DOUBLE_EQ(ocr_edit_cost("QA76.73 .CI5 I995", "QA76.73 .C15 1995", 0.5), 1.0);
  EXPECT_DOUBLE_EQ(ocr_edit_cost("QA76.73 .CX5 1995", "QA76.73 .C15 1995", 0.5), 1.0);
}

// the rarer forms of docs/call_numbers.md match as the common one does
TEST(CatalogIndexTest, TheRarerFormsMatchToo) {
  const CatalogIndex catalog({"G4364 .C6 1922 .S3", "G4364 .C6 1950 .S3", "M452 .B42 op.59 1990", "M3.1 .M6 K.331",
                              "D570.3 77th .K5", "D570.3 78th .K5"});
  const auto map = catalog.match("G4364 .C6 I922 .S3");
  ASSERT_TRUE(map);
  EXPECT_EQ(map->call_number, "G4364 .C6 1922 .S3");
  // a narrow space the engine did not read costs nothing: spaces are ignored
  const auto opus = catalog.match("M452 .B42 op.591990");
  ASSERT_TRUE(opus);
  EXPECT_EQ(opus->call_number, "M452 .B42 op.59 1990");
  EXPECT_DOUBLE_EQ(opus->cost, 0.0);
  EXPECT_EQ(catalog.match("M3.1 .M6 K.33l").value_or(CatalogMatch{}).call_number, "M3.1 .M6 K.331");
  // ordinals one apart are neighbours too close for a reading that lost the digit
  EXPECT_FALSE(catalog.match("D570.3 7_th .K5"));
}

TEST(CatalogIndexTest, NeighboursTooCloseToTellApartGiveNoMatch) {
  // "v.l" is as near to v.1 as a confusion, and only half a step further from v.2
  EXPECT_FALSE(kCatalog.match("PQ548 .C764 1981 v.l"));
  // a missing digit leaves .C15 and .C153 one edit apart
  EXPECT_FALSE(kCatalog.match("QA76.73 .C15_ 1995"));
  // but an exact reading is its entry, however near the next one is
  ASSERT_TRUE(kCatalog.match("PQ548 .C764 1981 v.1"));
  EXPECT_EQ(kCatalog.match("PQ548 .C764 1981 v.1")->call_number, "PQ548 .C764 1981 v.1");
}

TEST(CatalogIndexTest, FarReadingsAndEmptyOnesMatchNothing) {
  EXPECT_FALSE(kCatalog.match("TK5105 .A1 2001"));
  EXPECT_FALSE(kCatalog.match(""));
  EXPECT_FALSE(CatalogIndex({}).match("QA76"));
}

TEST(NearestToSoughtTest, AReadingAFewCharactersOffIsTheBookSought) {
  // the benchmark's narrow books, seed 2: the label of 'QC6242.76 .L3 1989' read as below
  const std::vector<std::string> readings = {"PN9239 .P3 1971", "0242 .T6 3 1989", "PQ25 .G4 Q8 1986"};
  EXPECT_EQ(nearest_to_sought(readings, {true, false, true}, "QC6242.76 .L3 1989"), std::optional<std::size_t>(1));
}

TEST(NearestToSoughtTest, NothingNearOrNothingClearlyNearestIsNoAnswer) {
  EXPECT_EQ(nearest_to_sought({"PN9239 .P3 1971", "PQ25 .G4 Q8 1986"}, {false, false}, "QC6242.76 .L3 1989"),
            std::nullopt);
  // two readings as near as each other
  EXPECT_EQ(nearest_to_sought({"QC6242.76 .L8 1988", "QC6242.76 .L5 1989"}, {false, false}, "QC6242.76 .L3 1989"),
            std::nullopt);
  EXPECT_EQ(nearest_to_sought({}, {}, "QC6242.76 .L3 1989"), std::nullopt);
}

TEST(NearestToSoughtTest, TheNearestBeingAnotherBooksLabelIsNoAnswer) {
  EXPECT_EQ(nearest_to_sought({"QC6242.76 .L8 1989", "PN9239 .P3 1971"}, {true, false}, "QC6242.76 .L3 1989"),
            std::nullopt);
}

TEST(NearestToSoughtTest, MismatchedListsAreAnInputError) {
  EXPECT_THROW(nearest_to_sought({"QC6242.76 .L3 1989"}, {}, "QC6242.76 .L3 1989"), InputError);
}

}  // namespace
}  // namespace librarian::lcc
