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
