#include "librarian/app/grasp_command.h"

#include <iostream>
#include <map>
#include <memory>

#include "librarian/app/cli.h"
#include "librarian/app/common_options.h"
#include "librarian/app/grasp_recording.h"
#include "librarian/bridge/lcm_robot.h"
#include "librarian/common/atomic_file.h"
#include "librarian/common/error.h"
#include "librarian/evaluation/grasp_benchmark.h"
#include "librarian/kinematics/librarian_arm.h"
#include "librarian/tasks/robot_session.h"
#include "librarian/vision/ocr_engine.h"

namespace librarian::app {
namespace {

// what `librarian grasp` was asked
struct GraspCommandOptions {
  SceneOptions scene;
  DriverOptions driver;
  std::string book;
  std::string engine = "tesseract";
  double setup_error = 0.01;
  std::string feature_target;  // a calibrate-grasp file; empty: the built-in s*
  std::string catalog;         // a catalog file, for robots without a referee
  std::string video;
  std::string plot;
};

// what the command prints, and its exit code
struct Outcome {
  nlohmann::json json;
  int exit_code = kSuccess;
};

std::optional<std::filesystem::path> path_or_none(const std::string& text) {
  if (text.empty()) return std::nullopt;
  return std::filesystem::path(text);
}

// the grasp on a robot with no referee behind it: it starts where it stands, before the
// shelf, and the result is the robot's own account
Outcome grasp_unrefereed(const GraspCommandOptions& o, const tasks::GraspTaskOptions& task, GraspRecorder& recorder) {
  if (o.catalog.empty())
    throw InputError("--driver " + o.driver.driver + " needs --catalog: the library's call numbers");
  const tasks::Catalog catalog = tasks::Catalog::load_file(o.catalog);
  const std::unique_ptr<vision::OcrEngine> engine = vision::make_ocr_engine(o.engine);
  tasks::RobotSession robot(
      robot_maker(o.driver, o.scene.gl)(evaluation::RobotRequest{o.scene.scene_file(), o.scene.seed, std::nullopt}));
  tasks::start_robot(robot.robot());
  const kinematics::ArmModel arm = kinematics::librarian_arm_model();
  tasks::GraspTaskResult result = tasks::run_grasp_task(robot.robot(), arm, catalog, o.book, *engine, task, &recorder);
  // a device error of a robot on the wire says why: its link went quiet
  if (const auto link = bridge::find_lcm_link(robot.robot()); link && link->lost())
    result.reason += " (the link to the robot was lost: nothing from it within the link timeout)";
  return {tasks::to_json(result), result.success || result.refused ? kSuccess : kRuntimeFailure};
}

// the grasp in the simulator, set up and scored by the referee
Outcome grasp_refereed(const GraspCommandOptions& o, const tasks::GraspTaskOptions& task, GraspRecorder& recorder) {
  if (!o.catalog.empty())
    throw InputError("--catalog is for drivers other than sim: the simulator's referee reads the scene's own books");
  evaluation::RefereedGraspOptions refereed;
  refereed.scene = o.scene.scene_file();
  refereed.seed = o.scene.seed;
  refereed.book = o.book;
  refereed.engine = o.engine;
  refereed.setup_error = o.setup_error;
  refereed.task = task;
  refereed.outside_view = !o.video.empty();
  const evaluation::GraspReport report =
      evaluation::run_refereed_grasp(robot_maker(o.driver, o.scene.gl), refereed, &recorder);
  return {evaluation::to_json(report), report.success || report.episode.refused ? kSuccess : kRuntimeFailure};
}

int run_grasp_command(const GraspCommandOptions& o) {
  tasks::GraspTaskOptions task = tasks::default_grasp_task_options();
  if (!o.feature_target.empty()) task.feature = tasks::load_feature_calibration(o.feature_target);
  task.grasp.frames_throughout = !o.video.empty();
  GraspRecorder recorder(path_or_none(o.plot), path_or_none(o.video), 1.0 / task.grasp.camera_period);
  recorder.set_target(o.book);
  const Outcome outcome =
      o.driver.driver == "sim" ? grasp_refereed(o, task, recorder) : grasp_unrefereed(o, task, recorder);
  // the result first: a plot or video that cannot be written does not lose it
  std::cout << outcome.json.dump(2) << std::endl;
  recorder.finish(task.grasp.grasp);
  return outcome.exit_code;
}

}  // namespace

std::function<int()> add_grasp_command(CLI::App& app) {
  auto o = std::make_shared<GraspCommandOptions>();
  CLI::App* command = app.add_subcommand(
      "grasp",
      "Grasp and extract one book: from a view of the shelf with its label in view, the hybrid force/vision reach, "
      "the nails, the regrasp and the extraction run on the cameras, the wrist sensor and the joint states alone. "
      "With --driver sim the referee first puts the robot before the book (as a search would leave it) and scores the "
      "result against the ground truth. Prints the result as JSON; exit 0 when the book is held or refused, 1 when "
      "the grasp failed.");
  add_scene_options(*command, o->scene);
  add_driver_options(*command, o->driver);
  command->add_option("--book", o->book, "Call number of the book to fetch")->required();
  command->add_option("--engine", o->engine, "OCR engine that identifies the label (default tesseract)")
      ->check(CLI::IsMember(vision::ocr_engine_names()));
  command
      ->add_option("--setup-error", o->setup_error, "Largest sideways error of the start pose, m (default 0.01; sim)")
      ->check(CLI::Range(0.0, 0.03));
  command->add_option("--feature-target", o->feature_target,
                      "s* from `librarian calibrate-grasp --out` (default: built in)");
  command->add_option(
      "--catalog", o->catalog,
      "The library's call numbers, one a line (needed by drivers other than sim, whose scene has its own)");
  command->add_option("--video", o->video, "Write the left camera's view of the grasp to this .mp4 or .avi");
  command->add_option("--plot", o->plot, "Write force, feature-error and motion plots (PNG) into this folder");
  return [o] { return run_grasp_command(*o); };
}

std::function<int()> add_calibrate_grasp_command(CLI::App& app) {
  auto scene = std::make_shared<SceneOptions>();
  auto driver = std::make_shared<DriverOptions>();
  auto out = std::make_shared<std::string>();
  CLI::App* command = app.add_subcommand(
      "calibrate-grasp",
      "Learn the visual servo's desired feature s* offline: put the gripper where it should be in front of a book "
      "(from the simulated scene's ground truth) and store where the label's left edge sits in the image.");
  add_scene_options(*command, *scene);
  add_driver_options(*command, *driver);
  command->add_option("--out", *out, "Write the calibration JSON here (default: print it)");
  return [scene, driver, out] {
    const tasks::FeatureCalibration c =
        evaluation::calibrate_grasp_feature(robot_maker(*driver, scene->gl), scene->scene_file(), scene->seed);
    const nlohmann::json j = tasks::to_json(c);
    if (out->empty()) {
      std::cout << j.dump(2) << std::endl;
    } else {
      write_file_atomically(*out, j.dump(2) + "\n");
    }
    return static_cast<int>(kSuccess);
  };
}

std::function<int()> add_eval_grasp_command(CLI::App& app) {
  auto scenes = std::make_shared<std::vector<std::string>>();
  auto seeds = std::make_shared<std::string>("1..2");
  auto json = std::make_shared<bool>(false);
  auto scene = std::make_shared<SceneOptions>();
  auto driver = std::make_shared<DriverOptions>();
  auto options = std::make_shared<evaluation::GraspBenchmarkOptions>();
  CLI::App* command = app.add_subcommand(
      "eval-grasp",
      "The grasp benchmark: grasp books of each scene and seed (free books nearest the view target, or drawn from "
      "every shelf with --draw shelves) and report the "
      "success rate, the time per cm of book, forces, slip and the servo's convergence.");
  command
      ->add_option(
          "--scene", *scenes,
          "Scene YAML files (repeat for several; the benchmark set is scenes/default.yaml and scenes/grasp/*.yaml, "
          "of which the headline figures leave out tilted_books.yaml, whose leaning books --leaning picks)")
      ->required();
  command->add_option("--seeds", *seeds, "Seeds A..B (default 1..2)");
  command->add_option("--books", options->books_per_seed, "Books per scene and seed (default 2)")
      ->check(CLI::Range(1, 50));
  command
      ->add_option("--setup-error", options->grasp.setup_error,
                   "Largest sideways error of the start pose, m (default 0.01)")
      ->check(CLI::Range(0.0, 0.03));
  add_scene_options(*command, *scene, false, false, true);
  add_driver_options(*command, *driver);
  command->add_flag("--json", *json, "Print every grasp and the summary as JSON");
  command->add_flag("--leaning", options->leaning_only,
                    "Grasp only books that lean on a neighbour (nearest the view target first), as in "
                    "scenes/grasp/tilted_books.yaml");
  command
      ->add_option("--draw", options->draw,
                   "Which books: nearest (free books nearest the scene's view target, the default) or shelves "
                   "(drawn by the seed from every shelf height in turn: scenes/grasp/whole_bookcase.yaml)")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, evaluation::BookDraw>{{"nearest", evaluation::BookDraw::nearest_view},
                                                      {"shelves", evaluation::BookDraw::every_shelf}},
          CLI::ignore_case));
  return [scenes, seeds, json, scene, driver, options] {
    if (driver->driver != "sim")
      throw InputError("eval-grasp needs the simulator (its referee reads the ground truth): choose --driver sim");
    const SeedRange range = parse_seed_range(*seeds, "--seeds");
    options->first_seed = range.first;
    options->last_seed = range.last;
    options->scenes.assign(scenes->begin(), scenes->end());
    const evaluation::GraspBenchmark benchmark =
        evaluation::run_grasp_benchmark(robot_maker(*driver, scene->gl), *options);
    std::cout << (*json ? evaluation::to_json(benchmark).dump(2) + "\n" : evaluation::format_table(benchmark));
    std::cout.flush();
    return static_cast<int>(kSuccess);
  };
}

}  // namespace librarian::app
