#include "librarian/evaluation/grasp_benchmark.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <map>
#include <random>

#include "librarian/common/error.h"
#include "librarian/common/seed_streams.h"
#include "librarian/controllers/grasp_limits.h"
#include "librarian/evaluation/outside_view.h"
#include "librarian/kinematics/librarian_arm.h"
#include "librarian/scene/mjcf_writer.h"
#include "librarian/scene/scene_description.h"
#include "librarian/tasks/robot_session.h"
#include "librarian/tasks/stereo_capture.h"
#include "librarian/vision/label_segmentation.h"

namespace librarian::evaluation {
namespace {

Eigen::Vector3d vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

// the simulated world behind a robot the maker made
std::shared_ptr<sim::SimSession> simulated(const hal::Robot& robot, const char* what) {
  std::shared_ptr<sim::SimSession> session = sim::find_session(robot);
  if (!session) {
    throw InputError(std::string(what) +
                     " needs the simulator (its referee reads the ground truth): choose --driver sim");
  }
  return session;
}

// the report of a book refused before its set-up
GraspReport refused_report(const scene::GeneratedBook& book, const tasks::GraspTaskResult& refusal) {
  GraspReport report;
  report.episode = refusal;
  report.reason = refusal.reason;
  report.book_width_cm = book.size[0] * 100.0;
  report.book_mass_kg = book.mass;
  return report;
}

// the true size and weight beyond the gripper's limits (for scoring the refusals)
bool beyond_limits(const scene::GeneratedBook& book, const controllers::GraspLimits& limits) {
  return book.size[0] > limits.max_width || book.mass > limits.max_mass;
}

}  // namespace

void add_to_totals(const GraspReport& r, bool beyond, GraspBenchmark& b) {
  if (!r.unsettled_books.empty()) ++b.unsettled;
  if (!r.welded_books_touched.empty()) ++b.touched_welded;
  if (r.episode.seen_width_m) b.width_errors_mm.push_back(*r.episode.seen_width_m * 1000.0 - r.book_width_cm * 10.0);
  // a refusal is right only for a book truly beyond the gripper's limits, for that reason;
  // attempting such a book is a missed refusal, not a grasp to count
  const bool out_of_reach = r.episode.failure == controllers::GraspFailure::refused_out_of_reach;
  if (out_of_reach) ++b.out_of_reach;
  const bool refused = r.episode.refused;
  if (refused && r.episode.grasp_ran && r.episode.failure == controllers::GraspFailure::refused_too_heavy) {
    ++b.put_backs;
    if (r.book_displacement_mm && *r.book_displacement_mm <= 10.0 && r.neighbour_displacement_mm <= 10.0)
      ++b.clean_put_backs;
  }
  if (refused && beyond && !out_of_reach) {
    ++b.refusals;
    return;
  }
  if (beyond) {
    ++b.missed_refusals;
    return;
  }
  if (refused && !out_of_reach) ++b.wrong_refusals;
  ++b.attempts;
  if (r.success) {
    ++b.successes;
    b.time_s += r.episode.time_s;
    b.width_cm += r.book_width_cm;
  }
  if (controllers::is_safety_limit(r.episode.failure)) ++b.limit_violations;
  if (r.lateral_error_at_contact_mm) b.contact_errors_mm.push_back(std::abs(*r.lateral_error_at_contact_mm));
}

GraspReport run_refereed_grasp(const RobotMaker& make_robot, const RefereedGraspOptions& options,
                               tasks::GraspTaskObserver* observer) {
  if (!(options.setup_error >= 0.0 && options.setup_error <= 0.03))
    throw InputError("--setup-error must be in [0, 0.03] m");
  const scene::SceneDescription scene = scene::load_scene_or_default(options.scene);
  const scene::World generated = scene::build_world(scene, options.seed);
  // welded where the scene's view is: the robot made for it frees the books around it
  const scene::GeneratedBook& book = find_shelved_book(generated.library, options.book);
  const tasks::Catalog catalog = library_catalog(generated.library);
  const std::unique_ptr<vision::OcrEngine> engine = vision::make_ocr_engine(options.engine);
  // the books free around the one sought, wherever it stands (physics.dynamic_radius)
  tasks::RobotSession robot(make_robot(RobotRequest{options.scene, options.seed, book.position}));
  GraspReferee referee(simulated(robot.robot(), "a refereed grasp"), book.call_number);
  const double offset = setup_offset(options.seed, options.setup_error);
  try {
    referee.place_at_reading_view(offset, options.task.reach);
  } catch (const OutOfReachError& e) {
    // a refusal before anything moves: the reading view in front of the book is out of reach
    GraspReport refused = refused_report(
        book, tasks::refused_before_moving(book.call_number, controllers::GraspFailure::refused_out_of_reach,
                                           std::string("out of reach: ") + e.what()));
    refused.beyond_limits = beyond_limits(book, controllers::grasp_limits(options.task.grasp.grasp));
    return refused;
  }
  tasks::start_robot(robot.robot());

  tasks::GraspTaskOptions task = options.task;
  task.approach_offset = offset;
  task.plane_seed = options.seed;
  tasks::GraspTaskObservers observers;
  observers.add(&referee);
  std::optional<OutsideViewFrames> outside;
  if (options.outside_view && observer) outside.emplace(sim::find_session(robot.robot()), observer);
  observers.add(outside ? &*outside : observer);
  const kinematics::ArmModel arm = kinematics::librarian_arm_model();
  const std::shared_ptr<sim::SimSession> session = sim::find_session(robot.robot());
  const SimulationCost before = cost_so_far(*session);
  const tasks::GraspTaskResult result =
      tasks::run_grasp_task(robot.robot(), arm, catalog, book.call_number, *engine, task, &observers);
  GraspReport report = referee.score(result);
  report.beyond_limits = beyond_limits(book, controllers::grasp_limits(options.task.grasp.grasp));
  report.simulation = cost_since(before, *session);
  return report;
}

std::optional<LabelInView> find_label_in_view(sim::SimSession& sim, const hal::Robot& robot,
                                              const scene::GeneratedBook& book, const cv::Mat& left) {
  const hal::StereoCalibration calibration = sim.camera_calibration(robot.camera->readout());  // the truth
  const Eigen::Isometry3d world_T_left =
      tasks::planar_pose(sim.world().base_pose().x(), sim.world().base_pose().y(), sim.world().base_pose().z()) *
      sim.arm_model().forward(robot.arm->joint_state().position, calibration.end_effector_frame) *
      calibration.ee_T_left;
  // where the true edge centre projects: the label found nearest it is the book's
  const Eigen::Vector3d edge = world_T_left.inverse() * book_frame(book).edge;
  const Eigen::Matrix3d& k = calibration.left.K;
  const cv::Point2d expected(k(0, 0) * edge.x() / edge.z() + k(0, 2), k(1, 1) * edge.y() / edge.z() + k(1, 2));
  double best = 15.0;
  std::optional<LabelInView> found;
  for (const vision::LabelQuad& label : vision::segment_labels(left)) {
    const cv::Point2d c = controllers::edge_centre(label);
    if (std::hypot(c.x - expected.x, c.y - expected.y) < best) {
      best = std::hypot(c.x - expected.x, c.y - expected.y);
      found = LabelInView{label, edge.z()};
    }
  }
  return found;
}

tasks::FeatureCalibration calibrate_grasp_feature(const RobotMaker& make_robot,
                                                  const std::optional<std::filesystem::path>& scene,
                                                  std::uint64_t seed) {
  const std::vector<std::string> books = benchmark_books(scene, seed, 1);
  if (books.empty()) throw InputError("calibrate-grasp: the scene has no free book near its view target");
  tasks::RobotSession session(make_robot(RobotRequest{scene, seed, std::nullopt}));
  hal::Robot& robot = session.robot();
  const std::shared_ptr<sim::SimSession> sim = simulated(robot, "calibrate-grasp");
  const scene::GeneratedBook& book = find_book(sim->ground_truth().library, books.front());
  const BookFrame frame = book_frame(book);
  place_robot(*sim, book, controllers::approach_pose(frame.axes(), frame.edge, tasks::kCalibrationWidth),
              kinematics::frames::kTcp, tasks::kCalibrationWidth);
  tasks::start_robot(robot);
  sim->world().advance(0.2);
  robot.read_all(robot.clock->now(), hal::Duration(0.002));
  const tasks::StereoPair view = tasks::capture_pair(robot);
  const std::optional<LabelInView> found = find_label_in_view(*sim, robot, book, view.left);
  if (!found) throw RuntimeError("calibrate-grasp: the calibration book's label was not segmented in view");
  const Eigen::Matrix3d& k = robot.camera->calibration().left.K;
  return {(controllers::edge_centre(found->label).x - k(0, 2)) / k(0, 0), found->depth, tasks::kCalibrationWidth};
}

namespace {

// whether books[i] has a neighbour on either side on its own shelf
bool between_neighbours(const std::vector<scene::GeneratedBook>& books, std::size_t i) {
  if (i == 0 || i + 1 >= books.size()) return false;
  const auto same_shelf = [&](const scene::GeneratedBook& n) {
    return n.shelf == books[i].shelf && n.bookcase == books[i].bookcase && n.module == books[i].module;
  };
  return same_shelf(books[i - 1]) && same_shelf(books[i + 1]);
}

// books of the shelf nearest the view target, nearest first, with free neighbours
std::vector<std::string> nearest_view_books(const scene::SceneDescription& scene, const scene::World& world, int count,
                                            bool leaning_only) {
  const Eigen::Vector3d target = vec(scene.robot.view.target);
  const auto& books = world.library.books;
  std::vector<std::pair<double, std::size_t>> order;
  for (std::size_t i = 0; i < books.size(); ++i) {
    if (!between_neighbours(books, i)) continue;
    const auto& b = books[i];
    if (b.flags.missing || !b.dynamic || !books[i - 1].dynamic || !books[i + 1].dynamic) continue;
    if (leaning_only && !b.flags.tilted) continue;
    order.emplace_back((vec(b.position) - target).norm(), i);
  }
  std::sort(order.begin(), order.end());
  std::vector<std::string> codes;
  for (const auto& [distance, i] : order) {
    if (static_cast<int>(codes.size()) >= count) break;
    codes.push_back(books[i].call_number);
  }
  return codes;
}

// books drawn from every shelf height in turn, the heights' order and the books drawn by seed
std::vector<std::string> every_shelf_books(const scene::World& world, std::uint64_t seed, int count,
                                           bool leaning_only) {
  const auto& books = world.library.books;
  std::map<int, std::vector<std::size_t>> by_shelf;
  for (std::size_t i = 0; i < books.size(); ++i) {
    if (!between_neighbours(books, i) || books[i].flags.missing) continue;
    if (leaning_only && !books[i].flags.tilted) continue;
    by_shelf[books[i].shelf].push_back(i);
  }
  std::mt19937_64 random(stream_seed(seed, streams::kBenchmarkDraw));
  std::vector<int> shelves;
  for (const auto& [shelf, indices] : by_shelf) shelves.push_back(shelf);
  std::shuffle(shelves.begin(), shelves.end(), random);
  std::vector<std::string> codes;
  for (bool drew = true; drew && static_cast<int>(codes.size()) < count;) {
    drew = false;
    for (const int shelf : shelves) {
      std::vector<std::size_t>& left = by_shelf[shelf];
      if (left.empty() || static_cast<int>(codes.size()) >= count) continue;
      const std::size_t pick = std::uniform_int_distribution<std::size_t>(0, left.size() - 1)(random);
      codes.push_back(books[left[pick]].call_number);
      left.erase(left.begin() + static_cast<std::ptrdiff_t>(pick));
      drew = true;
    }
  }
  return codes;
}

// the books of a scene already built for `seed`
std::vector<std::string> books_of(const scene::SceneDescription& scene, const scene::World& world, std::uint64_t seed,
                                  int count, bool leaning_only, BookDraw draw) {
  return draw == BookDraw::every_shelf ? every_shelf_books(world, seed, count, leaning_only)
                                       : nearest_view_books(scene, world, count, leaning_only);
}

}  // namespace

std::vector<std::string> benchmark_books(const std::optional<std::filesystem::path>& scene_file, std::uint64_t seed,
                                         int count, bool leaning_only, BookDraw draw) {
  const scene::SceneDescription scene = scene::load_scene_or_default(scene_file);
  return books_of(scene, scene::build_world(scene, seed), seed, count, leaning_only, draw);
}

double GraspBenchmark::worst_contact_error_mm() const {
  return contact_errors_mm.empty() ? 0.0 : *std::max_element(contact_errors_mm.begin(), contact_errors_mm.end());
}

GraspBenchmark run_grasp_benchmark(const RobotMaker& make_robot, const GraspBenchmarkOptions& options) {
  if (options.last_seed < options.first_seed) throw InputError("--seeds: the range A..B must have A <= B");
  if (options.books_per_seed < 1 || options.books_per_seed > 50) throw InputError("--books must be in [1, 50]");
  // every scene file is read before the first grasp: a typo in the last is found at once
  std::vector<scene::SceneDescription> descriptions;
  for (const std::filesystem::path& scene : options.scenes) descriptions.push_back(scene::load_scene_file(scene));
  // a robot that cannot be made (a bad --robot-config, a scene the backend refuses) ends the
  // benchmark; anything after that is the book's own failure
  std::exception_ptr robot_failure;
  const RobotMaker checked_maker = [&](const RobotRequest& request) {
    try {
      return make_robot(request);
    } catch (...) {
      robot_failure = std::current_exception();
      throw;
    }
  };
  GraspBenchmark b;
  const controllers::GraspLimits limits = controllers::grasp_limits(options.grasp.task.grasp.grasp);
  for (std::size_t s = 0; s < options.scenes.size(); ++s) {
    const std::filesystem::path& scene = options.scenes[s];
    for (std::uint64_t seed = options.first_seed; seed <= options.last_seed; ++seed) {
      // the ground truth the refusals are scored against
      const scene::World generated = scene::build_world(descriptions[s], seed);
      for (const std::string& code :
           books_of(descriptions[s], generated, seed, options.books_per_seed, options.leaning_only, options.draw)) {
        RefereedGraspOptions grasp = options.grasp;
        grasp.scene = scene;
        grasp.seed = seed;
        grasp.book = code;
        GraspReport r;
        try {
          r = run_refereed_grasp(checked_maker, grasp);
        } catch (const std::exception& e) {
          if (robot_failure) std::rethrow_exception(robot_failure);
          // one book that cannot be set up or run is a failure of that book, not of the benchmark
          r.episode.book = code;
          r.scored_failure = ScoredFailure::error;
          r.reason = std::string("error: ") + e.what();
        }
        spdlog::info("{} seed {} '{}' ({:.1f} cm): {} in {:.2f} s: {}", scene.string(), seed, code, r.book_width_cm,
                     r.success           ? "held"
                     : r.episode.refused ? "refused"
                                         : "FAILED",
                     r.episode.time_s, r.reason);
        nlohmann::json j = to_json(r);
        j["scene"] = scene.string();
        j["seed"] = seed;
        const bool beyond = beyond_limits(find_shelved_book(generated.library, code), limits);
        j["beyond_limits"] = beyond;
        b.grasps.push_back(j);
        add_to_totals(r, beyond, b);
      }
    }
  }
  return b;
}

nlohmann::json to_json(const GraspBenchmark& b) {
  return {{"grasps", b.grasps},
          {"attempts", b.attempts},
          {"successes", b.successes},
          {"refusals", b.refusals},
          {"wrong_refusals", b.wrong_refusals},
          {"missed_refusals", b.missed_refusals},
          {"out_of_reach", b.out_of_reach},
          {"success_rate", b.success_rate()},
          {"s_per_cm", b.s_per_cm()},
          {"limit_violations", b.limit_violations},
          {"put_backs", b.put_backs},
          {"clean_put_backs", b.clean_put_backs},
          {"max_lateral_error_at_contact_mm", b.worst_contact_error_mm()},
          {"spine_width_errors_mm", b.width_errors_mm},
          {"grasps_in_scenes_not_at_rest", b.unsettled},
          {"grasps_that_touched_a_welded_book", b.touched_welded}};
}

std::string format_table(const GraspBenchmark& b) {
  std::string out = "| measure | ours | papers | target |\n|---|---|---|---|\n";
  out += fmt::format("| grasp success | {:.3f} ({}/{}) | - | >= 0.95 |\n", b.success_rate(), b.successes, b.attempts);
  out += fmt::format(
      "| refused, beyond the gripper's limits (too wide: seen, before touching; too heavy: weighed, put back) | {} | - "
      "| all of them |\n",
      b.refusals);
  out += fmt::format("| attempted although beyond the limits | {} | - | 0 |\n", b.missed_refusals);
  out += fmt::format(
      "| weighed too heavy and put back: within 1 cm of its place, no neighbour moved 1 cm | {} of {} "
      "| - | all of them |\n",
      b.clean_put_backs, b.put_backs);
  out += fmt::format("| refused although within the limits (counted as failures) | {} | - | 0 |\n", b.wrong_refusals);
  out += fmt::format("| refused out of reach (counted as failures) | {} | - | 0 |\n", b.out_of_reach);
  out += fmt::format("| safety-limit violations | {} | - | 0 |\n", b.limit_violations);
  out += fmt::format("| time per cm of book (successes) | {:.2f} s | 1.5 s | <= 1.2 s |\n", b.s_per_cm());
  if (!b.width_errors_mm.empty()) {
    double sum = 0.0, worst = 0.0;
    for (double e : b.width_errors_mm) {
      sum += e;
      worst = std::max(worst, std::abs(e));
    }
    out += fmt::format("| spine's width as seen, error: mean, largest | {:+.2f} mm, {:.2f} mm ({} books) | - | - |\n",
                       sum / static_cast<double>(b.width_errors_mm.size()), worst, b.width_errors_mm.size());
  }
  out += fmt::format("| lateral error at contact, max | {:.2f} mm | - | < 2 mm |\n", b.worst_contact_error_mm());
  out += fmt::format("| grasps whose scene was not at rest (`unsettled_books`) | {} | - | 0 |\n", b.unsettled);
  out += fmt::format("| grasps that touched a welded book (`welded_books_touched`) | {} | - | 0 |\n", b.touched_welded);
  return out;
}

}  // namespace librarian::evaluation
