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

nlohmann::json fetch_row(const std::string& kind, bool on_shelves, bool misplaced, bool right, bool delivered) {
  return {{"kind", kind},
          {"scene", "library"},
          {"success", right},
          {"result",
           {{"truth", {{"on_shelves", on_shelves}, {"misplaced", misplaced}, {"home_stale", misplaced}}},
            {"verdict_right", right},
            {"delivered_truly", delivered},
            {"wrong_book", false},
            {"collisions", nlohmann::json::array()},
            {"time_s", {{"navigate", 10.0}, {"search", on_shelves ? 20.0 : 40.0}}},
            {"views", 4}}}};
}

TEST(SummaryTest, FetchFiguresCountVerdictsByWhatTheTruthSays) {
  const std::vector<nlohmann::json> fetches = {fetch_row("fetch", true, false, true, true),
                                               fetch_row("fetch", true, false, true, false),
                                               fetch_row("fetch", true, true, false, false),
                                               fetch_row("fetch", false, false, true, false),
                                               fetch_row("search", true, false, false, false),
                                               rows()[0],
                                               {{"kind", "fetch"}, {"failure", "timeout"}, {"result", nullptr}}};
  const std::vector<FetchFigures> figures = fetch_figures(fetches);
  ASSERT_EQ(figures.size(), 2u);
  const FetchFigures& f = figures[0];
  EXPECT_EQ(f.kind, "fetch");
  EXPECT_EQ(f.in_place, 2);
  EXPECT_EQ(f.in_place_right, 2);
  EXPECT_EQ(f.misplaced, 1);
  EXPECT_EQ(f.misplaced_right, 0);
  EXPECT_EQ(f.stale, 1);
  EXPECT_EQ(f.missing_right, 1);
  EXPECT_EQ(f.found, 2);
  EXPECT_EQ(f.delivered, 1);
  EXPECT_EQ(f.no_result, 1);
  EXPECT_THAT(f.search_s, ::testing::ElementsAre(20.0, 20.0, 20.0, 40.0));
  const std::string table = fetch_table(fetches);
  EXPECT_THAT(table, HasSubstr("| fetch | 2/2 (1.000) | 0/1 (0.000) | 1/1 (1.000) | - | 0/1 (0.000) | 1/2 (0.500) |"));
  EXPECT_THAT(table, HasSubstr("| search | 0/1 (0.000) | - | - | - | - | - |"));
  nlohmann::json unseen = fetch_row("search", true, false, true, false);
  unseen["result"]["truth"]["in_sight"] = false;
  const FetchFigures s = fetch_figures({unseen})[0];
  EXPECT_EQ(s.out_of_sight_right, 1);
  EXPECT_EQ(s.in_place, 0);
  EXPECT_EQ(s.found, 0);
  EXPECT_EQ(fetch_table(rows()), "");
}

}  // namespace
}  // namespace librarian::batch
