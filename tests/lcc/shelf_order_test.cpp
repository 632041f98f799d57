#include "librarian/lcc/shelf_order.h"

#include <gtest/gtest.h>

#include "librarian/common/error.h"

namespace librarian::lcc {
namespace {

using Entries = std::vector<std::optional<std::string>>;

// seed 3's PC6500 run as the catalog sorts it, with the 1 cm book's .G4 2018 among them
const std::vector<std::string> kShelf = {"PC6500 .G181 1980", "PC6500 .G306 1972", "PC6500 .G4 2018",
                                         "PC6500 .G599 1963", "PC6500.24 .G949 D67 1996"};

TEST(ShelfOrderTest, SortsIntoShelfOrderOnceEach) {
  EXPECT_EQ(in_shelf_order({"PC6500.24 .G949 D67 1996", "PC6500 .G4 2018", "PC6500 .G306 1972", "PC6500 .G599 1963",
                            "PC6500 .G181 1980", "PC6500 .G4 2018"}),
            kShelf);
  // numbers compare as numbers, not as text: QA76 before QA761
  EXPECT_EQ(in_shelf_order({"QA761 .B2", "QA76 .C15 1995 v.10", "QA76 .C15 1995 v.3"}),
            (std::vector<std::string>{"QA76 .C15 1995 v.3", "QA76 .C15 1995 v.10", "QA761 .B2"}));
}

TEST(ShelfOrderTest, AnUnparsableNumberIsNamed) {
  try {
    (void)in_shelf_order({"PC6500 .G4 2018", "6500 PC"});
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("6500 PC"), std::string::npos) << e.what();
  }
}

TEST(ShelfOrderTest, AnUnreadLabelBetweenTwoNeighboursIsTheBookBetweenThem) {
  const Entries seen = {"PC6500 .G306 1972", std::nullopt, "PC6500 .G599 1963"};
  EXPECT_EQ(entries_from_shelf_order(seen, kShelf),
            (Entries{"PC6500 .G306 1972", "PC6500 .G4 2018", "PC6500 .G599 1963"}));
}

TEST(ShelfOrderTest, ARunAsLongAsTheCatalogsGapIsFilledInOrder) {
  const Entries seen = {"PC6500 .G181 1980", std::nullopt, std::nullopt, "PC6500 .G599 1963", std::nullopt};
  EXPECT_EQ(entries_from_shelf_order(seen, kShelf),
            (Entries{"PC6500 .G181 1980", "PC6500 .G306 1972", "PC6500 .G4 2018", "PC6500 .G599 1963", std::nullopt}));
}

TEST(ShelfOrderTest, ARunWhoseCountOrEndsDisagreeIsLeftUnread) {
  // one label more than the catalog has books between (a book out of place, a second label)
  const Entries one_more = {"PC6500 .G306 1972", std::nullopt, std::nullopt, "PC6500 .G599 1963"};
  EXPECT_EQ(entries_from_shelf_order(one_more, kShelf), one_more);
  // one fewer (a book out on loan, a label the segmentation missed)
  const Entries one_fewer = {"PC6500 .G181 1980", std::nullopt, "PC6500 .G599 1963"};
  EXPECT_EQ(entries_from_shelf_order(one_fewer, kShelf), one_fewer);
  // ends out of order: a wrong match, or a book shelved out of place
  const Entries reversed = {"PC6500 .G599 1963", std::nullopt, "PC6500 .G306 1972"};
  EXPECT_EQ(entries_from_shelf_order(reversed, kShelf), reversed);
  // an end the catalog does not hold
  const Entries unknown_end = {"PC6500 .G306 1972", std::nullopt, "QA1 .A1 2000"};
  EXPECT_EQ(entries_from_shelf_order(unknown_end, kShelf), unknown_end);
  // a book another label of the row matched (a second copy, a wrong match) is in no run
  const Entries taken = {"PC6500 .G306 1972", std::nullopt, "PC6500 .G599 1963", "PC6500 .G4 2018"};
  EXPECT_EQ(entries_from_shelf_order(taken, kShelf), taken);
  // a run at the view's edge has one end only
  const Entries open = {std::nullopt, "PC6500 .G306 1972"};
  EXPECT_EQ(entries_from_shelf_order(open, kShelf), open);
}

TEST(ShelfOrderTest, MatchedLabelsKeepTheirEntries) {
  // neighbours matched side by side leave nothing to fill, whatever their places
  const Entries seen = {"PC6500 .G181 1980", "PC6500 .G599 1963", "PC6500 .G306 1972"};
  EXPECT_EQ(entries_from_shelf_order(seen, kShelf), seen);
  EXPECT_TRUE(entries_from_shelf_order({}, kShelf).empty());
}

}  // namespace
}  // namespace librarian::lcc
