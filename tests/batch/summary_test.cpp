#include "librarian/batch/summary.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace librarian::batch {
namespace {

using ::testing::HasSubstr;

std::vector<nlohmann::json> rows() {
  return {{{"kind", "grasp"}, {"scene", "a"}, {"success", true}, {"result", {{"time_s", 6.0}}}},
          {{"kind", "grasp"}, {"scene", "a"}, {"success", true}, {"result", {{"time_s", 8.0}}}},
          {{"kind", "grasp"}, {"scene", "a"}, {"success", false}, {"result", {{"failure", "pads_slipped"}}}},
          {{"kind", "grasp"}, {"scene", "b"}, {"success", false}, {"failure", "timeout"}, {"result", nullptr}},
          {{"kind", "read"}, {"scene", "a"}, {"success", true}, {"result", nlohmann::json::object()}}};
}

TEST(SummaryTest, GroupsByKindAndSceneWithTheirFailures) {
  const std::vector<EpisodeGroup> groups = group_by_kind_and_scene(rows());
  ASSERT_EQ(groups.size(), 3u);
  EXPECT_EQ(groups[0].kind, "grasp");
  EXPECT_EQ(groups[0].scene, "a");
  EXPECT_EQ(groups[0].episodes, 3);
  EXPECT_EQ(groups[0].successes, 2);
  EXPECT_THAT(groups[0].success_times_s, ::testing::ElementsAre(6.0, 8.0));
  EXPECT_EQ(groups[0].failures.at("pads_slipped"), 1);
  EXPECT_EQ(groups[1].failures.at("timeout"), 1);
  EXPECT_EQ(groups[2].kind, "read");
}

TEST(SummaryTest, TheTableShowsRatesTimesAndFailures) {
  const std::string table = summary_table(rows());
  EXPECT_THAT(table, HasSubstr("| 3 | grasp a | 2/3 (0.67) | 7.00 s | pads_slipped 1 |"));
  EXPECT_THAT(table, HasSubstr("| 1 | grasp b | 0/1 (0.00) | - | timeout 1 |"));
  EXPECT_EQ(failure_of(rows()[0]), "");
  EXPECT_EQ(failure_of({{"success", false}}), "failed");
}

}  // namespace
}  // namespace librarian::batch
