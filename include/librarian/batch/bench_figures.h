#pragma once
/// @file
/// The regression benchmarks' figures: what a benchmark's episodes (a batch's rows) measure,
/// the papers' figures beside them, and the verdict against a committed baseline.

#include <limits>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace librarian::batch {

/// How a figure is judged against its baseline.
enum class FigureKind {
  /// successes of trials: a drop that chance does not explain regresses (the exact McNemar test
  /// on the episodes both runs share where the figure counts episodes, else Fisher's, at 0.05)
  rate,
  lower_better,  ///< a time or an error: a rise beyond the baseline's tolerance regresses
  reported,      ///< shown beside the baseline, never a regression (the machine's speed)
};

/// One figure of one benchmark.
struct BenchFigure {
  std::string name;   ///< "<benchmark>.<figure>", e.g. "grasp.success"
  std::string title;  ///< what it measures, for the table
  FigureKind kind = FigureKind::reported;
  double value = std::numeric_limits<double>::quiet_NaN();  ///< NaN: no episode gave it
  int successes = 0;                                        ///< rate: its numerator
  int trials = 0;                                           ///< rate: its denominator
  /// lower_better: the rise allowed, value <= baseline * (1 + relative) + absolute
  double relative_tolerance = 0.0;
  double absolute_tolerance = 0.0;
  double papers = std::numeric_limits<double>::quiet_NaN();  ///< the papers' figure; NaN: they give none
  std::string unit;                                          ///< "s", "ms", ""
  /// rate of episodes: each episode's outcome by its key, for the paired test; empty for a rate
  /// of other things (labels, books)
  std::map<std::string, bool> outcomes;
};

/// The figures of one benchmark's rows, by the kinds of episode in them:
/// - grasp: success of the books within the gripper's limits (the referee's beyond_limits),
///   right refusals of those beyond, s per cm and mean time of the successes (simulated);
/// - read: labels read fully as read and wrong characters a label, segmentation recall,
///   ms per label (wall);
/// - track: books tracked under one id, ms per frame of segmentation and tracking (wall);
/// - every kind: its simulation cost (real-time factor, physics steps and rendered frames a
///   second of wall time where the episodes report them, episodes per hour per core).
std::vector<BenchFigure> bench_figures(const std::string& benchmark, const std::vector<nlohmann::json>& rows);

/// A figure against its baseline.
struct FigureVerdict {
  BenchFigure current;
  bool has_baseline = false;
  BenchFigure baseline;     ///< when has_baseline
  bool regression = false;  ///< beyond the tolerance (never for reported figures)
  std::string why;          ///< the test that flagged it, for the table
};

/// Each current figure against the baseline's figure of the same name. A figure the baseline
/// lacks, or whose value is NaN on either side, is no regression.
std::vector<FigureVerdict> compare_to_baseline(const std::vector<BenchFigure>& current,
                                               const std::vector<BenchFigure>& baseline);

/// The Markdown table of the verdicts: figure, this run, baseline, papers, verdict.
std::string verdict_table(const std::vector<FigureVerdict>& verdicts);

/// Figures as JSON (a "figures" array), and back. @throws InputError naming `where` and the
/// field of a malformed figure.
nlohmann::json to_json(const std::vector<BenchFigure>& figures);
std::vector<BenchFigure> figures_from_json(const nlohmann::json& json, const std::string& where);

}  // namespace librarian::batch
