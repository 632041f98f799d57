#pragma once
/// @file
/// Refereed grasps in simulation: one episode (`librarian grasp` on the simulator), the
/// offline calibration of s* (`calibrate-grasp`) and the benchmark over scenes and seeds
/// (`eval-grasp`). Robots come from the application's backend registry; the referee needs
/// the simulator behind them.

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "librarian/evaluation/grasp_referee.h"
#include "librarian/hal/robot.h"
#include "librarian/tasks/grasp_task.h"

namespace librarian::evaluation {

/// Makes the robot (not yet started) for a scene file (nullopt: the built-in default scene)
/// and a seed of its books: the application's registry with its --driver and --robot-config.
/// What an evaluation asks of the robot it makes.
struct RobotRequest {
  std::optional<std::filesystem::path> scene;  ///< nullopt: the built-in default scene
  std::uint64_t seed = 1;                      ///< of the scene's procedural content
  /// m, world: where a simulated robot's free books are centred (scene::PhysicsSettings::
  /// centre; a grasp asks for its book's place). nullopt: the scene's own
  std::optional<std::array<double, 3>> physics_centre;
};
using RobotMaker = std::function<hal::Robot(const RobotRequest& request)>;

/// One refereed grasp.
struct RefereedGraspOptions {
  std::optional<std::filesystem::path> scene;  ///< nullopt: the built-in default scene
  std::uint64_t seed = 1;
  std::string book;                  ///< the call number to fetch
  std::string engine = "tesseract";  ///< the OCR engine that identifies the target's label
  /// m, in [0, 0.03]: the set-up's largest sideways error (seeded), of the reading view and
  /// of the approach's start, which the servo corrects
  double setup_error = 0.01;
  tasks::GraspTaskOptions task = tasks::default_grasp_task_options();
  /// the observer's frames with an outside view of the robot beneath the camera's
  /// (OutsideViewFrames): for a video
  bool outside_view = false;
};

/// Sets up the simulated robot before `options.book` as a search would leave it, runs the
/// grasp episode with `observer` watching beside the referee, and scores it.
/// @throws InputError for a bad scene, an unknown, missing or welded book, a set-up out of
/// the arm's reach, or a robot that is not simulated.
GraspReport run_refereed_grasp(const RobotMaker& make_robot, const RefereedGraspOptions& options,
                               tasks::GraspTaskObserver* observer = nullptr);

/// A book's label as the referee finds it in the left image of a simulated robot: the
/// segmented label whose edge centre is nearest (within 15 px) where the true label's edge
/// centre projects, and the depth of that true point in the left camera's frame (m).
struct LabelInView {
  vision::LabelQuad label;
  double depth = 0.0;
};
std::optional<LabelInView> find_label_in_view(sim::SimSession& sim, const hal::Robot& robot,
                                              const scene::GeneratedBook& book, const cv::Mat& left);

/// The calibration routine: the gripper placed where it should be in front of the first
/// benchmark book of the scene (from the ground truth: the offline teaching of the paper),
/// the feature read there. @throws InputError when the scene has no such book, RuntimeError
/// when its label is not segmented.
tasks::FeatureCalibration calibrate_grasp_feature(const RobotMaker& make_robot,
                                                  const std::optional<std::filesystem::path>& scene,
                                                  std::uint64_t seed);

/// How a benchmark picks the books it grasps in a scene and seed.
enum class BookDraw {
  /// free books nearest the scene's view target whose neighbours on the shelf are free too,
  /// nearest first: the books around one view
  nearest_view,
  /// drawn by the seed (its own stream) from every shelf height of every bookcase, the
  /// heights in a drawn order and then again, each book one with a neighbour on either side
  /// on its shelf: the library as it comes (a refereed grasp frees the books around its own)
  every_shelf,
};

/// Call numbers of the books the benchmark grasps in a scene and seed, at most `count`, as
/// `draw` picks them. With `leaning_only`, only books that lean on a neighbour (the ground
/// truth's tilted flag).
std::vector<std::string> benchmark_books(const std::optional<std::filesystem::path>& scene, std::uint64_t seed,
                                         int count, bool leaning_only = false, BookDraw draw = BookDraw::nearest_view);

/// The benchmark's run.
struct GraspBenchmarkOptions {
  std::vector<std::filesystem::path> scenes;
  std::uint64_t first_seed = 1, last_seed = 2;
  int books_per_seed = 2;  ///< in [1, 50]
  bool leaning_only = false;
  BookDraw draw = BookDraw::nearest_view;
  RefereedGraspOptions grasp;  ///< scene, seed and book are the benchmark's
};

/// The benchmark's totals, scored from the ground truth.
struct GraspBenchmark {
  nlohmann::json grasps = nlohmann::json::array();  ///< every grasp's report, with scene, seed and beyond_limits
  int attempts = 0;  ///< books within the limits (a wrong refusal counts as a failed attempt)
  int successes = 0;
  int refusals = 0;          ///< refused, and truly beyond the limits
  int wrong_refusals = 0;    ///< refused for size or mass although within the limits
  int missed_refusals = 0;   ///< attempted although beyond the limits
  int out_of_reach = 0;      ///< refused out of reach: a failure here (the benchmark's books are meant to be reached)
  int limit_violations = 0;  ///< attempts that ended at a safety limit
  int put_backs = 0;         ///< books refused too heavy once weighed, and put back
  int clean_put_backs = 0;   ///< of them, left within 1 cm of their place, no neighbour moved 1 cm
  int unsettled = 0;         ///< grasps whose scene was not at rest
  double time_s = 0.0;       ///< over the successes
  double width_cm = 0.0;     ///< over the successes
  std::vector<double> contact_errors_mm;  ///< |lateral error at contact| of every grasp that touched
  std::vector<double> width_errors_mm;    ///< the spine's width as seen less the true one, every book seen
  int touched_welded = 0;                 ///< grasps in which something moving touched a welded book

  double success_rate() const { return attempts ? static_cast<double>(successes) / attempts : 0.0; }
  double s_per_cm() const { return width_cm > 0.0 ? time_s / width_cm : 0.0; }
  double worst_contact_error_mm() const;
};

/// Scores one grasp into `totals`, against `beyond_limits`, whether the book is truly beyond
/// the gripper's limits. A refusal is right only for such a book and only for its size or
/// mass; refused out of reach, a book within the limits is a failed attempt and one beyond
/// them a missed refusal.
void add_to_totals(const GraspReport& report, bool beyond_limits, GraspBenchmark& totals);

/// Runs the benchmark. Every scene file is read before the first grasp. A book that cannot be
/// set up or run is that book's failure, not the benchmark's; a robot that `make_robot` cannot
/// make ends the benchmark with its exception. Refusals are scored against the limits of
/// `options.grasp`'s grasp parameters. @throws InputError for bad options or scenes.
GraspBenchmark run_grasp_benchmark(const RobotMaker& make_robot, const GraspBenchmarkOptions& options);

nlohmann::json to_json(const GraspBenchmark& benchmark);
/// The figures as a Markdown table beside the papers' and the targets.
std::string format_table(const GraspBenchmark& benchmark);

}  // namespace librarian::evaluation
