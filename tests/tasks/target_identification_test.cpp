#include "librarian/tasks/target_identification.h"

#include <gtest/gtest.h>

namespace librarian::tasks {
namespace {

// the shelf order around narrow seed 4's PQ585 .P83 2013 v.1, as the catalog sorts it
const std::vector<std::string> kShelfOrder = {"PQ585 .H568 2021", "PQ585 .H971 1954", "PQ585 .P83 2013 v.1",
                                              "PQ585 .P83 2013 v.2", "PQ585 .P83 2013 v.3"};

TEST(IdentifyTargetTest, AnUnreadLabelBetweenTheTargetsNeighboursIsTheTarget) {
  const std::vector<SeenLabel> seen = {{"PQ585 .H568 2021", "PQ585 .H568 2021"},
                                       {"PQ585 .H971 1954", "PQ585 .H971 1954"},
                                       {std::nullopt, "PQ .L 3 w1"},
                                       {"PQ585 .P83 2013 v.2", "PQ585 .P83 2013 v.2"}};
  EXPECT_EQ(identify_target(seen, "PQ585 .P83 2013 v.1", kShelfOrder), 2u);
}

TEST(IdentifyTargetTest, ANeighbourMisreadTooStillPlacesTheTarget) {
  // the left neighbour read "PQ5 .M971 1934" (4 edits from PQ585 .H971 1954), the right exactly
  const std::vector<SeenLabel> seen = {{"PQ585 .H568 2021", "PQ585 .H568 2021"},
                                       {std::nullopt, "PQ5 .M971 1934"},
                                       {std::nullopt, "PQ .L 3 w1"},
                                       {"PQ585 .P83 2013 v.2", "PQ585 .P83 2013 v.2"}};
  EXPECT_EQ(identify_target(seen, "PQ585 .P83 2013 v.1", kShelfOrder), 2u);
  // with neither neighbour read exactly, nothing says which unread label it is
  std::vector<SeenLabel> both_misread = seen;
  both_misread[3] = {std::nullopt, "Q5 .R 2 v"};
  EXPECT_FALSE(identify_target(both_misread, "PQ585 .P83 2013 v.1", kShelfOrder).has_value());
}

TEST(IdentifyTargetTest, ARunOfUnreadLabelsAsLongAsTheCatalogsGapPlacesTheTargetInIt) {
  // narrow seed 4: H971 read confidently as "Q83 .H0 I98", the target as "PQ .Z I5 w1"; between
  // H568 and P83 v.2, read exactly, the catalog has two books and the view two unread labels
  const std::vector<SeenLabel> seen = {{"PQ585 .H568 2021", "PQ585 .H568 2021"},
                                       {std::nullopt, "Q83 .H0 I98"},
                                       {std::nullopt, "PQ .Z I5 w1"},
                                       {"PQ585 .P83 2013 v.2", "PQ585 .P83 2013 v.2"}};
  EXPECT_EQ(identify_target(seen, "PQ585 .P83 2013 v.1", kShelfOrder), 2u);
  // the target first in the run, and a run whose right end is no catalog entry: no answer
  const std::vector<std::string> longer = {"PQ585 .H568 2021", "PQ585 .P83 2013 v.1", "PQ585 .P83 2013 v.2",
                                           "PQ585 .P83 2013 v.3", "PQ585 .P9 2020"};
  const std::vector<SeenLabel> first = {{"PQ585 .H568 2021", "PQ585 .H568 2021"},
                                        {std::nullopt, "PQ .Z I5 w1"},
                                        {std::nullopt, "ZZ 9"},
                                        {std::nullopt, "ZZ 8"},
                                        {"PQ585 .P9 2020", "PQ585 .P9 2020"}};
  EXPECT_EQ(identify_target(first, "PQ585 .P83 2013 v.1", longer), 1u);
  std::vector<SeenLabel> unknown_end = first;
  unknown_end[4] = {"QA1 .A1 2000", "QA1 .A1 2000"};
  EXPECT_FALSE(identify_target(unknown_end, "PQ585 .P83 2013 v.1", longer).has_value());
  // one unread label more than the catalog's books between (a book out of place): no answer
  // from the order, and the readings are far from the call number
  std::vector<SeenLabel> one_more = seen;
  one_more.insert(one_more.begin() + 2, {std::nullopt, "ZZ"});
  EXPECT_FALSE(identify_target(one_more, "PQ585 .P83 2013 v.1", kShelfOrder).has_value());
}

vision::LabelQuad quad(float x, float y, float width, float height) {
  vision::LabelQuad label;
  label.corners = {cv::Point2f(x, y), cv::Point2f(x + width, y), cv::Point2f(x + width, y + height),
                   cv::Point2f(x, y + height)};
  return label;
}

TEST(ShelfRowsTest, LabelsGroupByShelfAndRunLeftToRight) {
  // two shelves, the labels given out of order
  const std::vector<vision::LabelQuad> labels = {quad(300, 40, 20, 30), quad(100, 42, 20, 30), quad(120, 160, 20, 30),
                                                 quad(200, 38, 20, 30), quad(40, 158, 20, 30)};
  const std::vector<std::vector<std::size_t>> rows = shelf_rows(labels);
  ASSERT_EQ(rows.size(), 2u);  // in the order of their leftmost labels
  EXPECT_EQ(rows[0], (std::vector<std::size_t>{4, 2}));
  EXPECT_EQ(rows[1], (std::vector<std::size_t>{1, 3, 0}));
  EXPECT_TRUE(shelf_rows({}).empty());
}

TEST(ShelfRowsTest, TheShelfOrderPlacesAnUnreadLabelBetweenReadNeighboursOnItsOwnShelf) {
  const std::vector<std::string> order = {"PQ585 .H568 2021", "PQ585 .H971 1954", "PQ585 .P83 2013 v.1",
                                          "QA76 .A1 2000"};
  const std::vector<vision::LabelQuad> labels = {quad(10, 40, 20, 30), quad(40, 40, 20, 30), quad(70, 40, 20, 30),
                                                 quad(10, 160, 20, 30)};
  const std::vector<std::optional<std::string>> entries = {"PQ585 .H568 2021", std::nullopt, "PQ585 .P83 2013 v.1",
                                                           std::nullopt};
  const std::vector<std::optional<std::string>> placed = entries_by_shelf_order(labels, entries, order);
  ASSERT_EQ(placed.size(), 4u);
  EXPECT_EQ(placed[0], entries[0]);
  EXPECT_EQ(placed[1], std::optional<std::string>("PQ585 .H971 1954"));
  EXPECT_EQ(placed[2], entries[2]);
  EXPECT_EQ(placed[3], std::nullopt);  // alone on its shelf: nothing to reason from
}

}  // namespace
}  // namespace librarian::tasks
