#include "librarian/app/grasp_evaluation.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <random>

#include "librarian/app/cli.h"
#include "librarian/app/plot.h"
#include "librarian/app/video_writer.h"
#include "librarian/common/atomic_file.h"
#include "librarian/common/error.h"
#include "librarian/controllers/grasp_episode.h"
#include "librarian/controllers/grasp_limits.h"
#include "librarian/controllers/joint_motion.h"
#include "librarian/kinematics/inverse_kinematics.h"
#include "librarian/kinematics/librarian_arm.h"
#include "librarian/lcc/call_number.h"
#include "librarian/lcc/catalog_index.h"
#include "librarian/lcc/shelf_order.h"
#include "librarian/scene/mjcf_writer.h"
#include "librarian/scene/scene_description.h"
#include "librarian/sim/sim_backend.h"
#include "librarian/vision/label_reader.h"
#include "librarian/vision/ocr_engine.h"
#include "robot_session.h"
#include "stereo_capture.h"

namespace librarian::app {
namespace {

// the identification view: level, at the papers' working distance from the label (d in Figure 9)
constexpr double kReadingDistance = 0.30;
constexpr double kReach = 0.72;  // m, arm mount to tcp, horizontally, at the approach's start: the
// book then comes out to about 0.68 m, where a level tool still leaves E1 inside its 137 degrees
constexpr double kMountForward = 0.12; // m, the arm's mount ahead of the base's centre
constexpr double kCalibrationWidth = 0.01;
// share of a catalog neighbour's characters its misread label may miss and still stand for it
constexpr double kNearNeighbourShare = 0.4;
constexpr double kMaxTurnInGrip = 30.0;  // degrees the held book may turn in the pads and still count as held

Eigen::VectorXd kGraspPosture() {
  Eigen::VectorXd q(7);
  q << 0.0, 0.3, 0.0, 1.9, 0.0, -0.9, 0.0;
  return q;
}

scene::SceneDescription load_scene(const std::optional<std::filesystem::path>& file) {
  return scene::load_scene_or_default(file);
}

Eigen::Vector3d vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

// the book's task frame from the ground truth: x along the shelf to the right, y down, z
// into the shelf, and E, the centre of the label's left edge
struct BookFrame {
  Eigen::Vector3d x, y, z, edge;
};

BookFrame book_frame(const scene::GeneratedBook& book) {
  const Eigen::Vector3d label = 0.25 * (vec(book.label_corners[0]) + vec(book.label_corners[1]) +
                                        vec(book.label_corners[2]) + vec(book.label_corners[3]));
  // the book's depth axis, toward its back: a tilted book's centre is off its label sideways
  // (the label is low on the spine), so the line from one to the other is not square to the
  // shelf, and the set-up stood 8 degrees askew in front of a book leaning 8
  const std::array<double, 4>& q = book.quaternion;
  Eigen::Vector3d into =
      Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix().col(1);
  if (into.dot(vec(book.position) - label) < 0.0) into = -into;
  into.z() = 0.0;
  BookFrame f;
  f.z = into.normalized();
  f.x = f.z.cross(Eigen::Vector3d::UnitZ()).normalized();
  f.y = f.z.cross(f.x);
  f.edge = 0.5 * (vec(book.label_corners[0]) + vec(book.label_corners[3]));
  return f;
}

Eigen::Matrix3d axes(const BookFrame& f) {
  Eigen::Matrix3d r;
  r << f.x, f.y, f.z;
  return r;
}

// the base stands square to the books, the arm's mount kReach behind the tcp
Eigen::Vector3d base_pose_for(const Eigen::Isometry3d& world_T_tcp, const BookFrame& f) {
  const Eigen::Vector3d mount = world_T_tcp.translation() - (kReach + kMountForward) * f.z;
  return {mount.x(), mount.y(), std::atan2(f.z.y(), f.z.x())};
}

Eigen::Isometry3d world_T_base(const Eigen::Vector3d& pose) { return planar_pose(pose.x(), pose.y(), pose.z()); }

const scene::GeneratedBook& find_book(const scene::GeneratedLibrary& library, const std::string& code) {
  const lcc::ParseResult parsed = lcc::parse(code);
  if (!parsed.ok()) throw lcc::InvalidCallNumber(code, parsed.error);
  const std::string canonical = parsed.value->canonical();
  for (const scene::GeneratedBook& book : library.books) {
    if (book.call_number == canonical && !book.flags.missing) {
      if (!book.dynamic) {
        throw InputError("book '" + canonical + "' is welded to its shelf in this scene (physics.dynamic_radius): it cannot be grasped");
      }
      return book;
    }
  }
  throw InputError("book '" + canonical + "' is not on any shelf of this scene and seed");
}

// what the library's catalog records of a book's size and weight: its thickness to the
// millimetre and its weight to 10 g, as measured when it was catalogued
controllers::BookDescription catalog_description(const scene::GeneratedBook& book) {
  return {std::round(book.size[0] * 1000.0) / 1000.0, std::round(book.mass * 100.0) / 100.0};
}

// the true size and weight beyond the gripper's limits (for scoring the refusals)
bool beyond_limits(const scene::GeneratedBook& book, const controllers::GraspLimits& limits) {
  return book.size[0] > limits.max_width || book.mass > limits.max_mass;
}

// the simulated robot teleported to the benchmark's start pose (set-up, not control)
struct Episode {
  std::shared_ptr<sim::SimSession> session;
  std::unique_ptr<RobotSession> robot;
  BookFrame frame;
  const scene::GeneratedBook* book = nullptr;
};

// `goal` is the pose of `frame` (tcp or camera) in the world; the base stands where the
// approach to the book is comfortable for the arm
Episode start_episode(const scene::SceneDescription& scene, std::uint64_t seed, const std::string& gl,
                      const std::string& code, const std::function<Eigen::Isometry3d(const Episode&)>& goal,
                      const std::string& frame, double width) {
  sim::SimBackendOptions backend;
  backend.scene = scene;
  backend.seed = seed;
  backend.gl = gl.empty() ? sim::default_gl_backend() : sim::parse_gl_backend(gl);
  Episode e;
  e.session = std::make_shared<sim::SimSession>(backend);
  e.book = &find_book(e.session->ground_truth().library, code);
  e.frame = book_frame(*e.book);
  const Eigen::Vector3d base = base_pose_for(controllers::approach_pose(axes(e.frame), e.frame.edge, width), e.frame);
  const kinematics::ArmModel& arm = e.session->arm_model();
  const Eigen::VectorXd start = Eigen::Map<const Eigen::VectorXd>(scene.robot.arm.data(), 7);
  // the arm in its vertical plane, elbow up (S2 cannot reach an elbow-down posture): the
  // wrist then bends up (W1 < 0) and levelling the pitched tool bends it further, away from
  // W1 = 0, where E2 and W2 align
  kinematics::IkOptions ik_options;
  ik_options.posture = kGraspPosture();
  ik_options.posture_gain = 0.5;
  const kinematics::IkResult ik =
      kinematics::solve_ik(arm, world_T_base(base).inverse() * goal(e), frame, kGraspPosture(), ik_options);
  if (!ik.converged) {
    throw InputError(fmt::format("book '{}': the start pose in front of it is out of the arm's reach ({:.1f} mm off)",
                                 e.book->call_number, ik.position_error * 1000.0));
  }
  spdlog::debug("set-up posture: {}", fmt::join(std::vector<double>(ik.q.data(), ik.q.data() + ik.q.size()), " "));
  e.session->world().set_start(base, ik.q, width);
  e.robot = std::make_unique<RobotSession>(sim::make_sim_robot(e.session));
  e.robot->robot.start();
  if (e.robot->robot.read_all(e.robot->robot.clock->now(), hal::Duration(0.002)) != hal::ReturnStatus::ok) {
    throw RuntimeError("the robot's first read failed");
  }
  return e;
}

int body_of(const sim::RobotWorld& world, const scene::GeneratedBook& book) {
  return world.model().id(mjOBJ_BODY, "book_" + std::to_string(book.id));
}

// the left nail's left face, where the simulation has it
Eigen::Vector3d true_left_nail_face(const sim::RobotWorld& world) {
  const int geom = world.model().id(mjOBJ_GEOM, "nail_left");
  const mjData* d = world.data().get();
  const Eigen::Vector3d centre(d->geom_xpos[3 * geom], d->geom_xpos[3 * geom + 1], d->geom_xpos[3 * geom + 2]);
  const Eigen::Vector3d x_axis(d->geom_xmat[9 * geom], d->geom_xmat[9 * geom + 3], d->geom_xmat[9 * geom + 6]);
  return centre - world.model().get()->geom_size[3 * geom] * x_axis;
}

// reads the labels left to right until one reads as the target's call number; else the
// reasoning of identify_target over all of them
std::optional<std::size_t> identify(const std::vector<vision::LabelQuad>& labels, const cv::Mat& image,
                                    const std::string& canonical, const std::vector<std::string>& catalog_in_order,
                                    const vision::LabelReader& reader, std::string& seen) {
  std::vector<SeenLabel> readings;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const vision::LabelReading reading = reader.read(image, labels[i]);
    seen += (seen.empty() ? "" : ", ") + std::string("'") + reading.text() + "'";
    spdlog::debug("label {} at x {:.0f}-{:.0f} px: '{}' (as read '{}'), confidence {:.2f}", i, labels[i].corners[0].x,
                  labels[i].corners[1].x, reading.text(), reading.as_read(), reading.confidence);
    if (reading.text() == canonical) return i;
    readings.push_back({reading.catalog_entry, reading.as_read()});
  }
  return identify_target(readings, canonical, catalog_in_order);
}

// the band of the image the labels occupy, a little wider
cv::Rect label_row(const std::vector<vision::LabelQuad>& labels, cv::Size size) {
  if (labels.empty()) return {};
  float top = static_cast<float>(size.height), bottom = 0.0F;
  for (const vision::LabelQuad& label : labels) {
    for (const cv::Point2f& c : label.corners) {
      top = std::min(top, c.y);
      bottom = std::max(bottom, c.y);
    }
  }
  const int margin = 8;
  const int y0 = std::max(0, static_cast<int>(top) - margin);
  const int y1 = std::min(size.height, static_cast<int>(bottom) + margin);
  return {0, y0, size.width, std::max(1, y1 - y0)};
}

double fit_time_constant(const std::vector<std::pair<double, double>>& errors) {
  // least squares of log|e| against t over the decay, from the first sample until the error
  // reaches the noise floor (0.3 mm)
  std::vector<std::pair<double, double>> use;
  for (const auto& [t, e] : errors) {
    if (std::abs(e) < 3e-4) break;
    use.emplace_back(t, std::log(std::abs(e)));
  }
  if (use.size() < 3) return 0.0;
  double st = 0, sl = 0, stt = 0, stl = 0;
  for (const auto& [t, l] : use) {
    st += t;
    sl += l;
    stt += t * t;
    stl += t * l;
  }
  const double n = static_cast<double>(use.size());
  const double slope = (n * stl - st * sl) / (n * stt - st * st);
  return slope < 0.0 ? -1.0 / slope : 0.0;
}

struct Trace {
  std::vector<double> t, push, lateral, width, depth, error_t, error_mm;
  std::vector<std::pair<double, std::string>> phases;
};

void write_plots(const std::filesystem::path& dir, const Trace& trace, const controllers::GraspParameters& p) {
  std::filesystem::create_directories(dir);
  PlotOptions force;
  force.title = "Wrist force (task frame, contact only)";
  force.x_label = "time (s)";
  force.y_label = "force (N)";
  force.horizontal_lines = {{p.push.law.desired_force, "f*"}};
  force.vertical_lines = trace.phases;
  write_plot(dir / "force.png",
             {{"push on the books (-f_z)", trace.t, trace.push, cv::Scalar(200, 60, 30)},
              {"lateral (f_x)", trace.t, trace.lateral, cv::Scalar(40, 150, 40)}},
             force);
  PlotOptions error;
  error.title = "Visual servoing: lateral error of the feature";
  error.x_label = "time (s)";
  error.y_label = "|error| (mm)";
  error.log_y = true;
  error.horizontal_lines = {{2.0, "2 mm"}};
  std::vector<double> magnitude;
  for (double e : trace.error_mm) magnitude.push_back(std::max(std::abs(e), 1e-3));
  write_plot(dir / "feature_error.png", {{"|s - s*| Z", trace.error_t, magnitude, cv::Scalar(30, 30, 200)}}, error);
  PlotOptions motion;
  motion.title = "Tool depth past first contact and gripper opening";
  motion.x_label = "time (s)";
  motion.y_label = "mm";
  motion.vertical_lines = trace.phases;
  write_plot(dir / "motion.png",
             {{"tcp depth (task z)", trace.t, trace.depth, cv::Scalar(160, 40, 160)},
              {"gripper opening", trace.t, trace.width, cv::Scalar(20, 140, 200)}},
             motion);
}

FeatureCalibration parse_calibration(const nlohmann::json& j, const std::string& source) {
  FeatureCalibration c;
  for (const char* key : {"x", "depth", "width"}) {
    if (!j.contains(key) || !j[key].is_number()) throw InputError(source + ": field '" + key + "' must be a number");
  }
  c.x = j["x"].get<double>();
  c.depth = j["depth"].get<double>();
  c.width = j["width"].get<double>();
  if (!(c.depth > 0.0 && c.depth < 2.0)) throw InputError(source + ": field 'depth' must be in (0, 2) m");
  if (!(c.width >= 0.0 && c.width <= 0.1)) throw InputError(source + ": field 'width' must be in [0, 0.1] m");
  if (!std::isfinite(c.x) || std::abs(c.x) > 2.0) throw InputError(source + ": field 'x' is not a normalised image coordinate");
  return c;
}

}  // namespace

std::optional<std::size_t> identify_target(const std::vector<SeenLabel>& labels, const std::string& canonical,
                                           const std::vector<std::string>& catalog_in_order) {
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i].entry == canonical) return i;
  }
  const auto at = std::find(catalog_in_order.begin(), catalog_in_order.end(), canonical);
  if (at != catalog_in_order.end() && at != catalog_in_order.begin() && at + 1 != catalog_in_order.end()) {
    const std::string& before = *(at - 1);
    const std::string& after = *(at + 1);
    for (std::size_t i = 1; i + 1 < labels.size(); ++i) {
      if (!labels[i].entry && labels[i - 1].entry == before && labels[i + 1].entry == after) return i;
    }
    // a neighbour the OCR misread too: read near its call number, and the other read exactly
    const auto near = [&](std::size_t i, const std::string& entry) {
      return labels[i].entry == entry ||
             (!labels[i].entry && lcc::ocr_edit_cost(labels[i].as_read, entry, 0.5) <= kNearNeighbourShare * entry.size());
    };
    for (std::size_t i = 1; i + 1 < labels.size(); ++i) {
      if (!labels[i].entry && ((labels[i - 1].entry == before && near(i + 1, after)) || (near(i - 1, before) && labels[i + 1].entry == after))) {
        return i;
      }
    }
  }
  // a run of unread labels between two read ones, as many as the catalog has books between
  // those two: the shelf's order puts the target at its place in the run (its neighbour was
  // misread as well, beyond the near rule)
  std::vector<std::optional<std::string>> matched;
  for (const SeenLabel& label : labels) matched.push_back(label.entry);
  const std::vector<std::optional<std::string>> placed = lcc::entries_from_shelf_order(matched, catalog_in_order);
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (!labels[i].entry && placed[i] == canonical) return i;
  }
  // a label that matched a catalog entry (not the target's) is another book's
  std::vector<bool> other_book(labels.size());
  std::vector<std::string> as_read(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) {
    other_book[i] = labels[i].entry.has_value();
    as_read[i] = labels[i].as_read;
  }
  return lcc::nearest_to_sought(as_read, other_book, canonical);
}

FeatureCalibration default_feature_calibration() {
  // `librarian calibrate-grasp` on the built-in default scene, seed 1
  return {0.10269863514919263, 0.3778467572507137, kCalibrationWidth};
}

FeatureCalibration load_feature_calibration(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot be read");
  try {
    return parse_calibration(nlohmann::json::parse(in), file.string());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string() + ": not valid JSON: " + e.what());
  }
}

std::vector<std::string> benchmark_books(const std::optional<std::filesystem::path>& scene_file, std::uint64_t seed, int count,
                                         bool leaning_only) {
  const scene::SceneDescription scene = load_scene(scene_file);
  const scene::World world = scene::build_world(scene, seed);
  const Eigen::Vector3d target = vec(scene.robot.view.target);
  const auto& books = world.library.books;
  // books of the shelf nearest the view target, nearest first, with free neighbours
  std::vector<std::pair<double, std::size_t>> order;
  for (std::size_t i = 1; i + 1 < books.size(); ++i) {
    const auto& b = books[i];
    const auto& left = books[i - 1];
    const auto& right = books[i + 1];
    const bool same_shelf = left.shelf == b.shelf && right.shelf == b.shelf && left.bookcase == b.bookcase &&
                            right.bookcase == b.bookcase && left.module == b.module && right.module == b.module;
    if (!same_shelf || b.flags.missing || !b.dynamic || !left.dynamic || !right.dynamic) continue;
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

FeatureCalibration calibrate_grasp_feature(const std::optional<std::filesystem::path>& scene_file, std::uint64_t seed,
                                           const std::string& gl) {
  const scene::SceneDescription scene = load_scene(scene_file);
  const std::vector<std::string> books = benchmark_books(scene_file, seed, 1);
  if (books.empty()) throw InputError("calibrate-grasp: the scene has no free book near its view target");
  const auto at_approach = [](const Episode& ep) {
    return controllers::approach_pose(axes(ep.frame), ep.frame.edge, kCalibrationWidth);
  };
  Episode e = start_episode(scene, seed, gl, books.front(), at_approach, kinematics::frames::kTcp, kCalibrationWidth);
  hal::Robot& robot = e.robot->robot;
  e.session->world().advance(0.2);
  robot.read_all(robot.clock->now(), hal::Duration(0.002));
  const StereoPair view = capture_pair(robot);
  const hal::StereoCalibration calibration = robot.camera->calibration();
  const Eigen::Isometry3d world_T_left =
      world_T_base(e.session->world().base_pose()) *
      e.session->arm_model().forward(robot.arm->joint_state().position, calibration.end_effector_frame) * calibration.ee_T_left;
  // where the true edge centre projects: the label found nearest it is the book's
  const Eigen::Vector3d edge = world_T_left.inverse() * e.frame.edge;
  const Eigen::Matrix3d& k = calibration.left.K;
  const cv::Point2d expected(k(0, 0) * edge.x() / edge.z() + k(0, 2), k(1, 1) * edge.y() / edge.z() + k(1, 2));
  const std::vector<vision::LabelQuad> labels = vision::segment_labels(view.left);
  double best = 15.0;
  std::optional<cv::Point2d> found;
  for (const vision::LabelQuad& label : labels) {
    const cv::Point2d c = controllers::edge_centre(label);
    if (std::hypot(c.x - expected.x, c.y - expected.y) < best) {
      best = std::hypot(c.x - expected.x, c.y - expected.y);
      found = c;
    }
  }
  if (!found) throw RuntimeError("calibrate-grasp: the calibration book's label was not segmented in view");
  return {(found->x - k(0, 2)) / k(0, 0), edge.z(), kCalibrationWidth};
}

GraspReport run_grasp(const GraspRunOptions& options) {
  const scene::SceneDescription scene = load_scene(options.scene);
  const FeatureCalibration calibration_of_feature =
      options.feature_calibration ? load_feature_calibration(*options.feature_calibration) : default_feature_calibration();
  if (!(calibration_of_feature.depth > 0.0)) throw InputError("the grasp's feature calibration is missing: run calibrate-grasp");
  if (!(options.setup_error >= 0.0 && options.setup_error <= 0.03)) throw InputError("--setup-error must be in [0, 0.03] m");
  if (options.plot_dir && std::filesystem::exists(*options.plot_dir) && !std::filesystem::is_directory(*options.plot_dir)) {
    throw InputError("--plot " + options.plot_dir->string() + ": exists and is not a folder");
  }
  if (options.video) {
    const std::string extension = options.video->extension().string();
    if (extension != ".mp4" && extension != ".avi") throw InputError("--video " + options.video->string() + ": must end in .mp4 or .avi");
  }
  std::unique_ptr<vision::OcrEngine> engine = vision::make_ocr_engine(options.engine);

  // a book the catalog records as beyond the gripper's limits is not attempted at all
  const controllers::GraspParameters grasp_parameters;
  controllers::BookDescription recorded_description;
  {
    const scene::World generated = scene::build_world(scene, options.seed);
    const scene::GeneratedBook& recorded = find_book(generated.library, options.book);
    recorded_description = catalog_description(recorded);
    if (const auto refusal = controllers::refusal_reason(recorded_description, controllers::grasp_limits(grasp_parameters))) {
      GraspReport report;
      report.book = recorded.call_number;
      report.refused = true;
      report.reason = *refusal;
      report.book_width_cm = recorded.size[0] * 100.0;
      report.book_mass_kg = recorded.mass;
      report.events.push_back({0.0, controllers::GraspPhase::failed, *refusal});
      return report;
    }
  }
  std::mt19937_64 random(options.seed);
  std::uniform_real_distribution<double> off(-options.setup_error, options.setup_error);
  const double offset = off(random);

  // the set-up: the camera level in front of the label, at the reading distance, off sideways
  // by the seeded error (the search's stand-in)
  const auto reading_view = [offset](const Episode& ep) {
    const Eigen::Vector3d label = ep.frame.edge + 0.5 * ep.book->label_size[0] * ep.frame.x;
    const Eigen::Vector3d camera = label - kReadingDistance * ep.frame.z + offset * ep.frame.x;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = axes(ep.frame);
    pose.translation() = camera;
    return pose;
  };
  Episode e = start_episode(scene, options.seed, options.gl, options.book, reading_view, kinematics::frames::kCamera, 0.01);
  const scene::GeneratedBook& book = *e.book;
  sim::RobotWorld& world = e.session->world();
  hal::Robot& robot = e.robot->robot;
  const kinematics::ArmModel& arm = e.session->arm_model();
  const hal::StereoCalibration calibration = robot.camera->calibration();
  const Eigen::Matrix3d& k = calibration.left.K;
  GraspReport report;
  report.book = book.call_number;
  report.book_width_cm = book.size[0] * 100.0;
  report.book_mass_kg = book.mass;

  // the robot's own view: the plane of the books, and which label is the target's
  const StereoPair view = capture_pair(robot);
  const std::vector<vision::LabelQuad> labels = vision::segment_labels(view.left);
  vision::PlaneParameters plane_parameters;
  plane_parameters.seed = options.seed;
  plane_parameters.region = label_row(labels, view.left.size());
  const vision::PlaneEstimate plane = vision::estimate_plane(view.left, view.right, calibration, plane_parameters);
  if (!plane.valid) {
    report.reason = "no plane estimate of the books in the reading view";
    return report;
  }
  std::vector<std::string> catalog_numbers;
  for (const scene::GeneratedBook& b : e.session->ground_truth().library.books) catalog_numbers.push_back(b.call_number);
  const std::vector<std::string> in_order = lcc::in_shelf_order(catalog_numbers);
  const lcc::CatalogIndex catalog(std::move(catalog_numbers));
  vision::LabelReader reader(*engine);
  reader.set_catalog(&catalog);
  std::string seen;
  const std::optional<std::size_t> target = identify(labels, view.left, book.call_number, in_order, reader, seen);
  if (!target) {
    report.reason = "the target's label was not identified in view (read: " + (seen.empty() ? "nothing" : seen) + ")";
    return report;
  }

  // the approach's start, from what was seen: the label's edge on the plane, the opening a
  // little under the label's width so the right nail lands on the spine
  const Eigen::Isometry3d base_T_left_reading =
      arm.forward(robot.arm->joint_state().position, calibration.end_effector_frame) * calibration.ee_T_left;
  const std::optional<Eigen::Vector3d> edge_left = controllers::point_on_plane(plane, k, controllers::edge_centre(labels[*target]));
  if (!edge_left) {
    report.reason = "the target's label is not on the books' plane";
    return report;
  }
  const double label_width = vision::label_width(labels[*target]) / k(0, 0) * edge_left->z();
  const double width = std::clamp(label_width - 0.003, 0.002, 0.09);
  const Eigen::Vector3d edge_base = base_T_left_reading * *edge_left;
  const Eigen::Isometry3d task_axes = controllers::books_task_frame(plane, base_T_left_reading, Eigen::Vector3d::Zero());
  {
    const Eigen::Vector3d z_world = world_T_base(world.base_pose()).linear() * task_axes.linear().col(2);
    spdlog::debug("plane: {} inliers; into the books (world) {:.4f} {:.4f} {:.4f}; the book's own {:.4f} {:.4f} {:.4f}: {:.2f} degrees apart",
                  plane.inliers, z_world.x(), z_world.y(), z_world.z(), e.frame.z.x(), e.frame.z.y(), e.frame.z.z(),
                  std::acos(std::clamp(z_world.dot(e.frame.z), -1.0, 1.0)) * 180.0 / M_PI);
  }
  // the arm's positioning error, which the servo corrects: the approach starts off sideways
  const Eigen::Isometry3d base_T_approach =
      Eigen::Translation3d(offset * task_axes.linear().col(0)) * controllers::approach_pose(task_axes.linear(), edge_base, width);
  kinematics::IkOptions approach_ik;
  approach_ik.posture = robot.arm->joint_state().position;
  approach_ik.posture_gain = 0.5;
  const kinematics::IkResult ik =
      kinematics::solve_ik(arm, base_T_approach, kinematics::frames::kTcp, robot.arm->joint_state().position, approach_ik);
  if (!ik.converged) {
    report.reason = "the approach's start is out of reach";
    return report;
  }
  spdlog::debug("approach posture: {}", fmt::join(std::vector<double>(ik.q.data(), ik.q.data() + ik.q.size()), " "));
  const controllers::LoopResult move = controllers::move_arm_to(robot, ik.q);
  if (!move.ok()) {
    report.reason = std::string("the move to the approach failed: ") + controllers::to_string(move.outcome) + " " + move.detail;
    return report;
  }

  // the scene must be at rest: a book that tipped or slid since it was generated (a lean its
  // neighbour did not hold) makes the set-up's view stale and the ground truth wrong. A book
  // that settles a degree is at rest enough (a lean held 2.14 times over settles 0.8)
  for (const scene::GeneratedBook& b : e.session->ground_truth().library.books) {
    if (!b.dynamic || b.flags.missing) continue;
    const Eigen::Isometry3d now = world.body_pose(body_of(world, b));
    const Eigen::Quaterniond generated(b.quaternion[0], b.quaternion[1], b.quaternion[2], b.quaternion[3]);
    const double turned = Eigen::AngleAxisd(generated.normalized().toRotationMatrix().transpose() * now.linear()).angle();
    const double moved = (now.translation() - vec(b.position)).norm();
    if (turned > 2.0 * M_PI / 180.0 || moved > 0.005) {
      spdlog::warn("the scene is not at rest: '{}' has turned {:.1f} degrees and moved {:.1f} mm since it was generated",
                   b.call_number, turned * 180.0 / M_PI, moved * 1000.0);
      report.unsettled_books.push_back(b.call_number);
    }
  }
  // there, the label again: where the plane and the arm's motion say it must be
  const Eigen::VectorXd q0 = robot.arm->joint_state().position;
  const Eigen::Isometry3d base_T_tcp = arm.forward(q0, kinematics::frames::kTcp);
  const Eigen::Isometry3d base_T_left = base_T_tcp * calibration.ee_T_left;
  const Eigen::Isometry3d now_T_reading = base_T_left.inverse() * base_T_left_reading;
  const Eigen::Vector3d predicted = now_T_reading * *edge_left;
  const StereoPair approach_view = capture_pair(robot);
  const std::vector<vision::LabelQuad> approach_labels = vision::segment_labels(approach_view.left);
  if (!(predicted.z() > 0.0)) {
    report.reason = "the target's label is behind the camera at the approach's start";
    return report;
  }
  // the arm is still, so the label is where it must be to a pixel or two. Where this view's
  // segmentation has no quad there (a touching neighbour's label cut in the wrong place), the
  // servo starts from the prediction and the reach waits for a frame that has one
  const controllers::StartTarget at_start = controllers::find_label_at_start(
      approach_labels, labels[*target],
      {k(0, 0) * predicted.x() / predicted.z() + k(0, 2), k(1, 1) * predicted.y() / predicted.z() + k(1, 2)}, edge_left->z(),
      predicted.z());
  if (at_start.seen) {
    spdlog::debug("the target's label found again at the approach's start, {:.1f} px from where it must be", at_start.miss);
  } else {
    // the nearest quad of the label's height (follow_label's choice with no distance bound),
    // to tell a prediction that missed from a label not segmented
    const cv::Point2d expected = controllers::edge_centre(at_start.quad);
    std::optional<double> nearest;
    if (const auto i = controllers::follow_label(approach_labels, at_start.quad, std::numeric_limits<double>::infinity())) {
      const cv::Point2d d = controllers::edge_centre(approach_labels[*i]) - expected;
      nearest = std::hypot(d.x, d.y);
    }
    spdlog::debug("the target's label is not found alone at the approach's start (its edge expected at ({:.1f}, {:.1f}) px, {}, "
                  "{:.1f} px allowed): the servo starts from where it must be",
                  expected.x, expected.y,
                  nearest ? fmt::format("the nearest quad of its height {:.1f} px away", *nearest) : std::string("no quad of its height"),
                  controllers::start_match_bound(at_start.quad));
  }

  controllers::GraspSetup setup;
  setup.base_T_task = controllers::books_task_frame(plane, base_T_left_reading, base_T_tcp.translation());
  setup.target = at_start.quad;
  setup.plane = controllers::move_plane(plane, now_T_reading);
  setup.initial_width = width;
  setup.recorded_width = recorded_description.width;
  setup.label_width = label_width;
  // s* moves by half the change of opening: the left nail is half the opening off the centre
  const double lateral = calibration_of_feature.x * calibration_of_feature.depth -
                         0.5 * (setup.initial_width - calibration_of_feature.width);
  setup.feature_target = {lateral / calibration_of_feature.depth, calibration_of_feature.depth};
  const cv::Mat& first_view = approach_view.left;

  // the ground truth the score needs: every other free book, and the target
  const int target_body = body_of(world, book);
  std::vector<std::pair<int, Eigen::Vector3d>> others;
  for (const scene::GeneratedBook& b : e.session->ground_truth().library.books) {
    if (b.id == book.id || !b.dynamic || b.flags.missing) continue;
    const int id = body_of(world, b);
    others.emplace_back(id, world.body_pose(id).translation());
  }
  const int tcp_site = world.model().id(mjOBJ_SITE, "tcp");

  controllers::GraspOptions grasp_options;
  grasp_options.grasp = grasp_parameters;  // the limits the refusal checked
  grasp_options.wrench.tool = controllers::librarian_tool_load();
  grasp_options.posture = kGraspPosture();
  grasp_options.frames_throughout = options.video.has_value();
  std::unique_ptr<VideoFile> video;
  if (options.video) video = std::make_unique<VideoFile>(*options.video, 1.0 / grasp_options.camera_period, first_view.size());
  Trace trace;
  std::vector<std::pair<double, double>> errors;
  controllers::GraspPhase last_phase = controllers::GraspPhase::reach;
  bool contact_seen = false;
  std::optional<Eigen::Isometry3d> tcp_T_book_gripped;
  int cycle = 0;
  const controllers::GraspObserver observer = [&](const controllers::GraspSample& s, const cv::Mat* frame) {
    if (frame && video) video->add(*frame);
    if (s.lateral_error) {
      const Eigen::Isometry3d world_T_left = world_T_base(world.base_pose()) *
                                             arm.forward(world.arm_position(), calibration.end_effector_frame) * calibration.ee_T_left;
      const Eigen::Vector3d edge_true = world_T_left.inverse() * book_frame(book).edge;
      const Eigen::Matrix3d book_axes = world.body_pose(target_body).linear();
      const double true_lean = std::atan2(book_axes.col(2).dot(e.frame.x), -book_axes.col(2).dot(e.frame.y));
      spdlog::debug("t {:.3f} servo: s {:.4f} (true {:.4f}) s* {:.4f} lateral error {:+.2f} mm, depth {:.4f} (true {:.4f}) X {:.4f} "
                    "(true {:.4f}); lean {:+.2f} deg (true {:+.2f}), roll {:+.2f} deg",
                    s.time, *s.feature, edge_true.x() / edge_true.z(), *s.desired_feature, *s.lateral_error * 1000.0,
                    *s.feature_depth, edge_true.z(), *s.feature * *s.feature_depth, edge_true.x(),
                    s.lean ? *s.lean * 180.0 / M_PI : 0.0, true_lean * 180.0 / M_PI, s.roll * 180.0 / M_PI);
      errors.emplace_back(s.time, *s.lateral_error);
      trace.error_t.push_back(s.time);
      trace.error_mm.push_back(*s.lateral_error * 1000.0);
    }
    if (!contact_seen && s.phase == controllers::GraspPhase::left_nail) {
      // in the book's own frame: its label's left edge against the nail's left face
      contact_seen = true;
      const Eigen::Vector3d face = world.body_pose(target_body).inverse() * true_left_nail_face(world);
      const double label_left = book.label_centre_in_book[0] - 0.5 * book.label_size[0];
      report.lateral_error_at_contact_mm = (face.x() - label_left - controllers::ApproachGeometry{}.nail_inside_label) * 1000.0;
      // the book's lean and the tool's roll, both as the turn of their x axes from the shelf's
      const auto turn_of = [&](const Eigen::Vector3d& x) { return std::atan2(x.dot(e.frame.y), x.dot(e.frame.x)); };
      const double lean = turn_of(world.body_pose(target_body).linear().col(0));
      report.book_lean_deg = lean * 180.0 / M_PI;
      report.roll_error_at_contact_deg = (turn_of(world.site_pose(tcp_site).linear().col(0)) - lean) * 180.0 / M_PI;
    }
    if (spdlog::should_log(spdlog::level::debug) && (s.phase != last_phase || cycle % 25 == 0)) {
      // where the nails really are against the book's sides and spine
      const Eigen::Isometry3d book_pose = world.body_pose(target_body);
      const Eigen::Vector3d centre = book_pose.translation();
      const Eigen::Vector3d left_face = true_left_nail_face(world);
      const int right_geom = world.model().id(mjOBJ_GEOM, "nail_right");
      const mjData* d = world.data().get();
      const Eigen::Vector3d right_centre(d->geom_xpos[3 * right_geom], d->geom_xpos[3 * right_geom + 1], d->geom_xpos[3 * right_geom + 2]);
      // the sides in the book's own frame: a book turned by a degree has its spine's corners
      // millimetres off where its centre and width put them
      const Eigen::Isometry3d book_pose_inverse = book_pose.inverse();
      const double left_of_side = (book_pose_inverse * left_face).x() + 0.5 * book.size[0];
      const double right_of_side = (book_pose_inverse * right_centre).x() - 0.5 * book.size[0];
      const double spine = (centre - e.frame.edge).dot(e.frame.z) - 0.5 * book.size[1];
      spdlog::debug("t {:.2f} {}: left nail face {:+.1f} mm from the book's left side, right nail centre {:+.1f} mm from its right "
                    "side; tcp {:+.1f} mm past the spine (spine moved {:+.1f} mm, turned {:+.2f} deg, leaning {:+.2f} deg); push {:.2f} N lateral {:.2f} N down {:.2f} N width {:.1f} mm; task x {:.1f} mm scale {:.2f}",
                    s.time, controllers::to_string(s.phase), left_of_side * 1000.0, right_of_side * 1000.0,
                    ((world.site_pose(tcp_site).translation() - e.frame.edge).dot(e.frame.z) - spine) * 1000.0, spine * 1000.0,
                    std::atan2(book_pose.linear().col(0).dot(e.frame.z), book_pose.linear().col(0).dot(e.frame.x)) * 180.0 / M_PI,
                    std::atan2(book_pose.linear().col(2).dot(e.frame.x), -book_pose.linear().col(2).dot(e.frame.y)) * 180.0 / M_PI,
                    -s.force.z(), s.force.x(), s.force.y(), s.gripper_width * 1000.0, s.position.x() * 1000.0, s.velocity_scale);
      if (spdlog::should_log(spdlog::level::trace)) {
        // what the gripper's geoms touch
        const mjModel* m = world.model().get();
        for (int c = 0; c < d->ncon; ++c) {
          const mjContact& contact = d->contact[c];
          const char* a = mj_id2name(m, mjOBJ_GEOM, contact.geom1);
          const char* b = mj_id2name(m, mjOBJ_GEOM, contact.geom2);
          const std::string names = std::string(a ? a : "?") + " " + (b ? b : "?");
          if (names.find("nail") == std::string::npos && names.find("finger") == std::string::npos) continue;
          spdlog::trace("  contact {} at {:.1f} {:.1f} {:.1f} mm, normal {:.2f} {:.2f} {:.2f}, depth {:.2f} mm", names,
                        contact.pos[0] * 1000.0, contact.pos[1] * 1000.0, contact.pos[2] * 1000.0, contact.frame[0],
                        contact.frame[1], contact.frame[2], -contact.dist * 1000.0);
        }
      }
    }
    if (s.phase != last_phase) {
      trace.phases.emplace_back(s.time, controllers::to_string(s.phase));
      if (s.phase == controllers::GraspPhase::pull_out) {
        tcp_T_book_gripped = world.site_pose(tcp_site).inverse() * world.body_pose(target_body);
      }
      last_phase = s.phase;
    }
    if (cycle++ % 5 == 0) {
      trace.t.push_back(s.time);
      trace.push.push_back(-s.force.z());
      trace.lateral.push_back(s.force.x());
      trace.width.push_back(s.gripper_width * 1000.0);
      trace.depth.push_back(s.position.z() * 1000.0);
    }
  };
  const controllers::GraspOutcome outcome = controllers::run_book_grasp(robot, arm, setup, grasp_options, observer);
  if (video && video->frames() > 0) video->finish();

  // the score, from the ground truth
  report.refused = outcome.refused;
  report.reason = outcome.reason;
  // a grasp ends with the book clear of the shelf; the hold after it only checks the grip
  report.time_s = outcome.success && outcome.clear_time ? *outcome.clear_time : outcome.duration;
  if (outcome.contact_time && outcome.gripped_time) report.grasp_time_s = *outcome.gripped_time - *outcome.contact_time;
  report.s_per_cm = report.book_width_cm > 0.0 ? report.time_s / report.book_width_cm : 0.0;
  report.peak_force_n = outcome.peak_force;
  report.payload_kg = outcome.payload.mass;
  report.events = outcome.events;
  for (const auto& [id, start] : others) {
    report.neighbour_displacement_mm =
        std::max(report.neighbour_displacement_mm, (world.body_pose(id).translation() - start).norm() * 1000.0);
  }
  const Eigen::Isometry3d world_T_book = world.body_pose(target_body);
  const Eigen::Isometry3d world_T_tcp = world.site_pose(tcp_site);
  if (tcp_T_book_gripped) {
    // the book's point that was at the tcp when the pads closed: where is it now, in the tcp's frame
    const Eigen::Vector3d grip_point = tcp_T_book_gripped->inverse().translation();
    report.slip_mm = ((world_T_tcp.inverse() * world_T_book) * grip_point).norm() * 1000.0;
    const Eigen::AngleAxisd turn((world_T_tcp.inverse() * world_T_book).linear() * tcp_T_book_gripped->linear().transpose());
    report.slip_deg = turn.angle() * 180.0 / M_PI;
  }
  const BookFrame f = book_frame(book);
  const double rear = (world_T_book.translation() - f.edge).dot(f.z) + 0.5 * book.size[1];
  const bool clear = rear < -0.01;
  const bool held = (world_T_book.translation() - world_T_tcp.translation()).norm() < 0.25;
  // a book that swung round in the grip is not held as a fetch needs it
  const bool firm = report.slip_deg <= kMaxTurnInGrip;
  report.success = outcome.success && clear && held && firm && report.neighbour_displacement_mm <= 10.0;
  if (outcome.success && !report.success) {
    report.reason = !clear  ? "the book is not clear of the shelf"
                    : !held ? "the book was dropped"
                    : !firm ? fmt::format("the book turned {:.0f} degrees in the grip", report.slip_deg)
                            : "a neighbouring book moved more than 1 cm";
  }
  const double tau = fit_time_constant(errors);
  if (tau > 0.0) report.servo_time_constant_s = tau;
  if (options.plot_dir) write_plots(*options.plot_dir, trace, grasp_options.grasp);
  return report;
}

nlohmann::json to_json(const GraspReport& r) {
  nlohmann::json j;
  j["book"] = r.book;
  j["success"] = r.success;
  j["refused"] = r.refused;
  j["reason"] = r.reason;
  j["time_s"] = r.time_s;
  j["grasp_time_s"] = r.grasp_time_s;
  j["s_per_cm"] = r.s_per_cm;
  j["book_width_cm"] = r.book_width_cm;
  j["book_mass_kg"] = r.book_mass_kg;
  j["payload_kg"] = r.payload_kg;
  j["peak_force_n"] = r.peak_force_n;
  j["slip_mm"] = r.slip_mm;
  j["slip_deg"] = r.slip_deg;
  j["neighbour_displacement_mm"] = r.neighbour_displacement_mm;
  j["lateral_error_at_contact_mm"] = r.lateral_error_at_contact_mm ? nlohmann::json(*r.lateral_error_at_contact_mm) : nlohmann::json();
  j["servo_time_constant_s"] = r.servo_time_constant_s ? nlohmann::json(*r.servo_time_constant_s) : nlohmann::json();
  j["book_lean_deg"] = r.book_lean_deg ? nlohmann::json(*r.book_lean_deg) : nlohmann::json();
  j["roll_error_at_contact_deg"] = r.roll_error_at_contact_deg ? nlohmann::json(*r.roll_error_at_contact_deg) : nlohmann::json();
  j["unsettled_books"] = r.unsettled_books;
  nlohmann::json events = nlohmann::json::array();
  for (const controllers::GraspEvent& ev : r.events) {
    events.push_back({{"t", ev.time}, {"phase", controllers::to_string(ev.phase)}, {"note", ev.note}});
  }
  j["events"] = events;
  return j;
}

std::function<int()> add_grasp_command(CLI::App& app) {
  auto options = std::make_shared<GraspRunOptions>();
  auto scene = std::make_shared<std::string>();
  auto calibration = std::make_shared<std::string>();
  auto video = std::make_shared<std::string>();
  auto plot = std::make_shared<std::string>();
  CLI::App* command = app.add_subcommand(
      "grasp",
      "Grasp and extract one book in simulation: the robot starts in front of the shelf with the label in view, then "
      "the hybrid force/vision reach, the nails, the regrasp and the extraction run on the cameras, the wrist sensor "
      "and the joint states alone. Prints the result as JSON.");
  command->add_option("--scene", *scene, "Scene YAML file (default: the built-in default scene)");
  command->add_option("--seed", options->seed, "Seed of the generated books (default 1)");
  command->add_option("--book", options->book, "Call number of the book to fetch")->required();
  command->add_option("--engine", options->engine, "OCR engine that identifies the label")
      ->check(CLI::IsMember(vision::ocr_engine_names()));
  command->add_option("--setup-error", options->setup_error, "Largest sideways error of the start pose, m (default 0.01)")
      ->check(CLI::Range(0.0, 0.03));
  command->add_option("--feature-target", *calibration, "s* from `librarian calibrate-grasp --out` (default: built in)");
  command->add_option("--video", *video, "Write the left camera's view of the grasp to this .mp4 or .avi");
  command->add_option("--plot", *plot, "Write force, feature-error and motion plots (PNG) into this folder");
  command->add_option("--gl", options->gl, "Off-screen GL backend: osmesa or egl")->check(CLI::IsMember({"osmesa", "egl"}));
  return [options, scene, calibration, video, plot] {
    if (!scene->empty()) options->scene = *scene;
    if (!calibration->empty()) options->feature_calibration = *calibration;
    if (!video->empty()) options->video = *video;
    if (!plot->empty()) options->plot_dir = *plot;
    const GraspReport report = run_grasp(*options);
    std::cout << to_json(report).dump(2) << std::endl;
    return static_cast<int>(report.success || report.refused ? kSuccess : kRuntimeFailure);
  };
}

std::function<int()> add_calibrate_grasp_command(CLI::App& app) {
  auto scene = std::make_shared<std::string>();
  auto seed = std::make_shared<std::uint64_t>(1);
  auto out = std::make_shared<std::string>();
  auto gl = std::make_shared<std::string>();
  CLI::App* command = app.add_subcommand(
      "calibrate-grasp",
      "Learn the visual servo's desired feature s* offline: put the gripper where it should be in front of a book "
      "(from the scene's ground truth) and store where the label's left edge sits in the image.");
  command->add_option("--scene", *scene, "Scene YAML file (default: the built-in default scene)");
  command->add_option("--seed", *seed, "Seed of the generated books (default 1)");
  command->add_option("--out", *out, "Write the calibration JSON here (default: print it)");
  command->add_option("--gl", *gl, "Off-screen GL backend: osmesa or egl")->check(CLI::IsMember({"osmesa", "egl"}));
  return [scene, seed, out, gl] {
    std::optional<std::filesystem::path> file;
    if (!scene->empty()) file = *scene;
    const FeatureCalibration c = calibrate_grasp_feature(file, *seed, *gl);
    const nlohmann::json j = {{"x", c.x}, {"depth", c.depth}, {"width", c.width}};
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
  auto per_seed = std::make_shared<int>(2);
  auto json = std::make_shared<bool>(false);
  auto leaning = std::make_shared<bool>(false);
  auto base = std::make_shared<GraspRunOptions>();
  CLI::App* command = app.add_subcommand(
      "eval-grasp",
      "The grasp benchmark: grasp books of each scene and seed (free books nearest the view target) and report the "
      "success rate, the time per cm of book, forces, slip and the servo's convergence.");
  command->add_option("--scene", *scenes, "Scene YAML files (repeat for several; the benchmark set is scenes/default.yaml and scenes/grasp/*.yaml, "
                      "of which the README's headline figures leave out tilted_books.yaml, whose leaning books --leaning picks)")
      ->required();
  command->add_option("--seeds", *seeds, "Seeds A..B (default 1..2)");
  command->add_option("--books", *per_seed, "Books per scene and seed (default 2)")->check(CLI::Range(1, 50));
  command->add_option("--setup-error", base->setup_error, "Largest sideways error of the start pose, m (default 0.01)")
      ->check(CLI::Range(0.0, 0.03));
  command->add_option("--gl", base->gl, "Off-screen GL backend: osmesa or egl")->check(CLI::IsMember({"osmesa", "egl"}));
  command->add_flag("--json", *json, "Print every grasp and the summary as JSON");
  command->add_flag("--leaning", *leaning,
                    "Grasp only books that lean on a neighbour (nearest the view target first), as in "
                    "scenes/grasp/tilted_books.yaml");
  return [scenes, seeds, per_seed, json, leaning, base] {
    const SeedRange range = parse_seed_range(*seeds, "--seeds");
    nlohmann::json all = nlohmann::json::array();
    int attempts = 0, successes = 0, refusals = 0, wrong_refusals = 0, missed_refusals = 0, limit_violations = 0, unsettled = 0;
    const controllers::GraspLimits limits = controllers::grasp_limits(controllers::GraspParameters{});
    double time = 0.0, width = 0.0;
    std::vector<double> contact_errors;
    for (const std::string& scene : *scenes) {
      for (std::uint64_t seed = range.first; seed <= range.last; ++seed) {
        // the ground truth the refusals are scored against
        const scene::World generated = scene::build_world(load_scene(std::filesystem::path(scene)), seed);
        for (const std::string& code : benchmark_books(std::filesystem::path(scene), seed, *per_seed, *leaning)) {
          GraspRunOptions options = *base;
          options.scene = scene;
          options.seed = seed;
          options.book = code;
          GraspReport r;
          try {
            r = run_grasp(options);
          } catch (const std::exception& e) {
            // one book that cannot be set up or run is a failure of that book, not of the benchmark
            r.book = code;
            r.reason = std::string("error: ") + e.what();
          }
          spdlog::info("{} seed {} '{}' ({:.1f} cm): {} in {:.2f} s: {}", scene, seed, code, r.book_width_cm,
                       r.success ? "held" : r.refused ? "refused" : "FAILED", r.time_s, r.reason);
          nlohmann::json j = to_json(r);
          j["scene"] = scene;
          j["seed"] = seed;
          // scoring, from the ground truth: a refusal is right only for a book truly beyond the
          // gripper's limits; attempting such a book is a missed refusal, not a grasp to count
          const bool beyond = beyond_limits(find_book(generated.library, code), limits);
          j["beyond_limits"] = beyond;
          all.push_back(j);
          if (!r.unsettled_books.empty()) ++unsettled;
          if (r.refused && beyond) {
            ++refusals;
            continue;
          }
          if (beyond) {
            ++missed_refusals;
            continue;
          }
          if (r.refused) ++wrong_refusals;
          ++attempts;
          if (r.success) {
            ++successes;
            time += r.time_s;
            width += r.book_width_cm;
          }
          if (r.reason.rfind("force limit", 0) == 0 || r.reason.rfind("torque limit", 0) == 0 ||
              r.reason.rfind("joint limit", 0) == 0 || r.reason.rfind("velocity limit", 0) == 0) {
            ++limit_violations;
          }
          if (r.lateral_error_at_contact_mm) contact_errors.push_back(std::abs(*r.lateral_error_at_contact_mm));
        }
      }
    }
    const double rate = attempts ? static_cast<double>(successes) / attempts : 0.0;
    const double per_cm = width > 0.0 ? time / width : 0.0;
    const double worst_contact = contact_errors.empty() ? 0.0 : *std::max_element(contact_errors.begin(), contact_errors.end());
    if (*json) {
      std::cout << nlohmann::json{{"grasps", all},
                                  {"attempts", attempts},
                                  {"successes", successes},
                                  {"refusals", refusals},
                                  {"wrong_refusals", wrong_refusals},
                                  {"missed_refusals", missed_refusals},
                                  {"success_rate", rate},
                                  {"s_per_cm", per_cm},
                                  {"limit_violations", limit_violations},
                                  {"max_lateral_error_at_contact_mm", worst_contact},
                                  {"grasps_in_scenes_not_at_rest", unsettled}}
                       .dump(2)
                << std::endl;
    } else {
      std::cout << fmt::format("| measure | ours | papers | target |\n|---|---|---|---|\n");
      std::cout << fmt::format("| grasp success | {:.3f} ({}/{}) | - | >= 0.95 |\n", rate, successes, attempts);
      std::cout << fmt::format("| refused before the attempt, beyond the gripper's limits | {} | - | all of them |\n", refusals);
      std::cout << fmt::format("| attempted although beyond the limits | {} | - | 0 |\n", missed_refusals);
      std::cout << fmt::format("| refused although within the limits (counted as failures) | {} | - | 0 |\n", wrong_refusals);
      std::cout << fmt::format("| safety-limit violations | {} | - | 0 |\n", limit_violations);
      std::cout << fmt::format("| time per cm of book (successes) | {:.2f} s | 1.5 s | <= 0.75 s |\n", per_cm);
      std::cout << fmt::format("| lateral error at contact, max | {:.2f} mm | - | < 2 mm |\n", worst_contact);
      std::cout << fmt::format("| grasps whose scene was not at rest (`unsettled_books`) | {} | - | 0 |\n", unsettled);
    }
    return static_cast<int>(kSuccess);
  };
}

}  // namespace librarian::app
