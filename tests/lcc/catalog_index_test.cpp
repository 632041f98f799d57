#include "librarian/lcc/catalog_index.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace librarian::lcc
