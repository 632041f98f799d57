#include "librarian/batch/bench_figures.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>

#include "librarian/common/error.h"

namespace librarian::batch {
namespace {

using ::testing::HasSubstr;

// "<prefix><i>" (streamed: GCC 12 misreads string concatenation as overlapping copies)
std::string key_of(const char* prefix, int i) {
  std::ostringstream key;
  key << prefix << i;
  return key.str();
}

nlohmann::json grasp_row(bool held, double width_cm, double time_s, bool beyond = false, bool refused = false) {
  return {
      {"kind", "grasp"},
      {"wall_s", 20.0},
      {"success", held},
      {"result",
       {{"success", held},
        {"refused", refused},
        {"failure", refused ? "refused_too_wide"
                    : held  ? "none"
                            : "pads_slipped"},
        {"time_s", time_s},
        {"book_width_cm", width_cm},
        {"beyond_limits", beyond},
        {"simulation", {{"physics_steps", 5000}, {"rendered_frames", 100}, {"simulated_s", 10.0}, {"wall_s", 5.0}}}}}};
}

std::map<std::string, BenchFigure> by_name(const std::vector<BenchFigure>& figures) {
  std::map<std::string, BenchFigure> out;
  for (const BenchFigure& f : figures) out[f.name] = f;
  return out;
}

TEST(BenchFiguresTest, GraspFiguresCountOnlyTheBooksWithinTheLimits) {
  std::vector<nlohmann::json> rows = {grasp_row(true, 2.0, 5.0), grasp_row(true, 3.0, 6.0), grasp_row(false, 2.0, 9.0),
                                      grasp_row(false, 9.0, 1.0, true, true)};
  for (std::size_t i = 0; i < rows.size(); ++i) rows[i]["key"] = key_of("grasp|s|1|B", static_cast<int>(i));
  const auto f = by_name(bench_figures("g", rows));
  EXPECT_EQ(f.at("g.success").successes, 2);
  EXPECT_EQ(f.at("g.success").trials, 3);
  EXPECT_EQ(f.at("g.refusals").successes, 1);
  EXPECT_DOUBLE_EQ(f.at("g.s_per_cm").value, 11.0 / 5.0);
  EXPECT_DOUBLE_EQ(f.at("g.s_per_cm").papers, 1.5);
  EXPECT_DOUBLE_EQ(f.at("g.time_s").value, 5.5);
  EXPECT_DOUBLE_EQ(f.at("g.episodes_per_hour_per_core").value, 180.0);
  EXPECT_DOUBLE_EQ(f.at("g.real_time_factor").value, 2.0);
  EXPECT_DOUBLE_EQ(f.at("g.physics_steps_per_s").value, 1000.0);
  EXPECT_DOUBLE_EQ(f.at("g.rendered_frames_per_s").value, 20.0);
  EXPECT_EQ(f.at("g.completed").successes, 4);
  EXPECT_EQ(f.at("g.success").outcomes.size(), 3u);  // by key, for the paired test
}

TEST(BenchFiguresTest, ReadAndTrackFiguresWeighByLabelsAndFrames) {
  const nlohmann::json read = {
      {"kind", "read"},
      {"wall_s", 10.0},
      {"success", true},
      {"result",
       {{"ocr",
         {{"as_read", {{"labels", 10}, {"read_fully", 0.9}, {"wrong_characters_per_label", 0.2}}},
          {"ms_per_label", 15.0}}},
        {"segmentation", {{"true_labels", 10}, {"matched", 10}}}}}};
  const nlohmann::json track = {
      {"kind", "track"},
      {"wall_s", 60.0},
      {"success", true},
      {"result",
       {{"tracking",
         {{"books", 20}, {"tracked_one_id", 19}, {"frames", 100}, {"segmentation_tracking_ms_per_frame", 0.9}}}}}};
  const auto f = by_name(bench_figures("v", {read, track}));
  EXPECT_EQ(f.at("v.labels_read_fully").successes, 9);
  EXPECT_DOUBLE_EQ(f.at("v.labels_read_fully").papers, 0.5);
  EXPECT_DOUBLE_EQ(f.at("v.wrong_characters_per_label").value, 0.2);
  EXPECT_DOUBLE_EQ(f.at("v.ms_per_label").value, 15.0);
  EXPECT_EQ(f.at("v.tracked").successes, 19);
  EXPECT_DOUBLE_EQ(f.at("v.tracked").papers, 0.91);
  EXPECT_DOUBLE_EQ(f.at("v.ms_per_frame").value, 0.9);
  EXPECT_FALSE(f.count("v.real_time_factor"));  // the vision episodes report no simulation cost
}

BenchFigure figure(const std::string& name, FigureKind kind, double value, int successes = 0, int trials = 0) {
  BenchFigure f;
  f.name = name;
  f.kind = kind;
  f.value = value;
  f.successes = successes;
  f.trials = trials;
  f.relative_tolerance = 0.1;
  f.absolute_tolerance = 0.0;
  return f;
}

TEST(BenchFiguresTest, OnlyDropsBeyondChanceAndRisesBeyondTheToleranceRegress) {
  const std::vector<BenchFigure> baseline = {figure("a", FigureKind::rate, 0.9, 18, 20),
                                             figure("t", FigureKind::lower_better, 2.0),
                                             figure("s", FigureKind::reported, 100.0)};
  const auto same =
      compare_to_baseline({figure("a", FigureKind::rate, 0.85, 17, 20), figure("t", FigureKind::lower_better, 2.19),
                           figure("s", FigureKind::reported, 1.0), figure("n", FigureKind::rate, 0.5, 1, 2)},
                          baseline);
  for (const FigureVerdict& v : same) EXPECT_FALSE(v.regression) << v.current.name;
  EXPECT_FALSE(same[3].has_baseline);
  const auto worse = compare_to_baseline(
      {figure("a", FigureKind::rate, 0.5, 10, 20), figure("t", FigureKind::lower_better, 2.21)}, baseline);
  EXPECT_TRUE(worse[0].regression);
  EXPECT_THAT(worse[0].why, HasSubstr("10/20 against 18/20: Fisher P"));
  EXPECT_TRUE(worse[1].regression);
  const std::string table = verdict_table(worse);
  EXPECT_THAT(table, HasSubstr("| a |"));
  EXPECT_THAT(table, HasSubstr("REGRESSION"));
}

TEST(BenchFiguresTest, TheSameEpisodesRunAgainAreJudgedByThoseThatChanged) {
  BenchFigure base = figure("g.success", FigureKind::rate, 0.0, 0, 0);
  BenchFigure now = base;
  for (int i = 0; i < 30; ++i) {
    base.outcomes[key_of("e", i)] = i < 20;
    now.outcomes[key_of("e", i)] = i < 15;  // five lost, none gained: 15/30 against 20/30
  }
  base.successes = 20, base.trials = 30, base.value = 20.0 / 30.0;
  now.successes = 15, now.trials = 30, now.value = 0.5;
  // unpaired, Fisher's test calls it chance (P = 0.15); paired, five losses and no gain is not
  const FigureVerdict paired = compare_to_baseline({now}, {base})[0];
  EXPECT_TRUE(paired.regression);
  EXPECT_THAT(paired.why, HasSubstr("5 of 30 episodes lost, 0 gained: McNemar"));
  now.outcomes["e25"] = true;  // one gained back: chance again
  EXPECT_FALSE(compare_to_baseline({now}, {base})[0].regression);
  // the outcomes go through JSON
  EXPECT_EQ(figures_from_json(to_json({base}), "b.json")[0].outcomes, base.outcomes);
}

TEST(BenchFiguresTest, FiguresGoThroughJsonAndBadOnesAreNamed) {
  std::vector<BenchFigure> figures = {figure("a", FigureKind::rate, 0.9, 18, 20),
                                      figure("t", FigureKind::lower_better, std::nan(""))};
  figures[1].papers = 1.5;
  const std::vector<BenchFigure> back = figures_from_json(to_json(figures), "b.json");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].successes, 18);
  EXPECT_TRUE(std::isnan(back[1].value));
  EXPECT_DOUBLE_EQ(back[1].papers, 1.5);
  nlohmann::json bad = to_json(figures);
  bad["figures"][1]["kind"] = "faster";
  try {
    figures_from_json(bad, "b.json");
    FAIL() << "a bad kind was taken";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("b.json: figures[1].kind"));
  }
  bad["figures"][1].erase("kind");
  EXPECT_THROW(figures_from_json(bad, "b.json"), InputError);
  EXPECT_THROW(figures_from_json(nlohmann::json::object(), "b.json"), InputError);
}

}  // namespace
}  // namespace librarian::batch
