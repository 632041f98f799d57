#include "librarian/app/vision_evaluation.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <limits>
#include <random>
#include <set>

#include "librarian/app/cli.h"
#include "robot_session.h"
#include "stereo_capture.h"
#include "librarian/common/error.h"
#include "librarian/controllers/control_loop.h"
#include "librarian/controllers/joint_motion.h"
#include "librarian/kinematics/inverse_kinematics.h"
#include "librarian/lcc/catalog_index.h"
#include "librarian/lcc/shelf_order.h"
#include "librarian/kinematics/librarian_arm.h"
#include "librarian/scene/mjcf_writer.h"
#include "librarian/scene/scene_description.h"
#include "librarian/sim/sim_backend.h"
#include "librarian/vision/plane_estimation.h"
#include "librarian/vision/vision_pipeline.h"

namespace librarian::app {
namespace {

constexpr double kDegrees = 180.0 / M_PI;
using Quad = std::vector<cv::Point2f>;

// a book's label as the left camera sees it
struct TruthLabel {
  std::size_t book = 0;
  Quad corners;
};

double iou(const Quad& a, const Quad& b) {
  Quad intersection;
  const double overlap = cv::intersectConvexConvex(a, b, intersection);
  const double both = cv::contourArea(a) + cv::contourArea(b) - overlap;
  return both > 0.0 ? overlap / both : 0.0;
}

Quad corners_of(const vision::LabelQuad& label) { return Quad(label.corners.begin(), label.corners.end()); }

Eigen::Isometry3d world_T_base(const hal::Pose2d& pose) { return planar_pose(pose.x, pose.y, pose.yaw); }

// where the robot's own readings put the left camera (the simulated odometry is exact)
Eigen::Isometry3d world_T_left(hal::Robot& robot, const kinematics::ArmModel& arm, const hal::StereoCalibration& calibration) {
  return world_T_base(robot.base->odometry().pose) *
         arm.forward(robot.arm->joint_state().position, calibration.end_effector_frame) * calibration.ee_T_left;
}

std::vector<TruthLabel> visible_labels(const scene::GeneratedLibrary& library, const Eigen::Isometry3d& world_T_camera,
                                       const hal::CameraIntrinsics& camera, double margin) {
  const Eigen::Isometry3d camera_T_world = world_T_camera.inverse();
  std::vector<TruthLabel> labels;
  for (std::size_t b = 0; b < library.books.size(); ++b) {
    const scene::GeneratedBook& book = library.books[b];
    if (book.flags.missing) continue;
    TruthLabel label{b, {}};
    bool inside = true;
    for (const auto& corner : book.label_corners) {
      const Eigen::Vector3d p = camera_T_world * Eigen::Vector3d(corner[0], corner[1], corner[2]);
      if (p.z() <= 0.05) {
        inside = false;
        break;
      }
      const Eigen::Vector2d uv = camera.project(p);
      if (uv.x() < margin || uv.y() < margin || uv.x() > camera.width - 1 - margin || uv.y() > camera.height - 1 - margin) inside = false;
      label.corners.emplace_back(static_cast<float>(uv.x()), static_cast<float>(uv.y()));
    }
    if (inside) labels.push_back(std::move(label));
  }
  return labels;
}

// the books' front, toward the camera: the mean normal of the labels in view
Eigen::Vector3d true_book_normal(const scene::GeneratedLibrary& library, const std::vector<TruthLabel>& labels) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const TruthLabel& label : labels) {
    const auto& c = library.books[label.book].label_corners;
    const Eigen::Vector3d a(c[0][0], c[0][1], c[0][2]), b(c[1][0], c[1][1], c[1][2]), d(c[3][0], c[3][1], c[3][2]);
    sum -= (b - a).cross(d - a).normalized();
  }
  return sum.normalized();
}

// the labels of a view by shelf, each shelf's left to right: a label joins the row whose last
// label's centre is within a label's height of its own, else starts a row of its own
std::vector<std::vector<std::size_t>> shelf_rows(const std::vector<vision::LabelQuad>& labels) {
  std::vector<cv::Point2f> centre(labels.size());
  std::vector<double> height(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const auto& c = labels[i].corners;
    centre[i] = 0.25F * (c[0] + c[1] + c[2] + c[3]);
    height[i] = 0.5 * (cv::norm(c[3] - c[0]) + cv::norm(c[2] - c[1]));
  }
  std::vector<std::size_t> by_x(labels.size());
  for (std::size_t i = 0; i < by_x.size(); ++i) by_x[i] = i;
  std::sort(by_x.begin(), by_x.end(), [&](std::size_t a, std::size_t b) { return centre[a].x < centre[b].x; });
  std::vector<std::vector<std::size_t>> rows;
  for (std::size_t i : by_x) {
    const auto row = std::find_if(rows.begin(), rows.end(), [&](const std::vector<std::size_t>& r) {
      return std::abs(centre[r.back()].y - centre[i].y) < std::max(height[r.back()], height[i]);
    });
    if (row == rows.end()) {
      rows.push_back({i});
    } else {
      row->push_back(i);
    }
  }
  return rows;
}

int best_match(const Quad& found, const std::vector<TruthLabel>& truth, double threshold) {
  int best = -1;
  double best_iou = threshold;
  for (std::size_t t = 0; t < truth.size(); ++t) {
    const double v = iou(found, truth[t].corners);
    if (v >= best_iou) {
      best_iou = v;
      best = static_cast<int>(t);
    }
  }
  return best;
}

// the scene's view target raised or lowered to the labels' row nearest to it, so that the
// closer reading view has the labels in the middle of the image
Eigen::Vector3d label_row_target(const scene::GeneratedLibrary& library, const scene::SceneDescription& scene) {
  Eigen::Vector3d target(scene.robot.view.target[0], scene.robot.view.target[1], scene.robot.view.target[2]);
  double nearest = std::numeric_limits<double>::infinity();
  double row_height = target.z();
  for (const scene::GeneratedBook& book : library.books) {
    if (book.flags.missing) continue;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const auto& c : book.label_corners) centre += 0.25 * Eigen::Vector3d(c[0], c[1], c[2]);
    const double distance = (centre - target).norm();
    if (distance < nearest) {
      nearest = distance;
      row_height = centre.z();
    }
  }
  target.z() = row_height;
  return target;
}

void save_view(const std::filesystem::path& folder, std::uint64_t seed, const std::string& what, const cv::Mat& image) {
  const std::filesystem::path file = folder / ("seed" + std::to_string(seed) + "_" + what + "_left.png");
  if (!cv::imwrite(file.string(), image)) throw RuntimeError("cannot write " + file.string());
}

bool move_camera_to(hal::Robot& robot, const kinematics::ArmModel& arm, const Eigen::Isometry3d& base_T_goal,
                    const std::string& frame, std::string& why) {
  const kinematics::IkResult ik = kinematics::solve_ik(arm, base_T_goal, frame, robot.arm->joint_state().position);
  if (!ik.converged) {
    why = "IK did not reach the view (" + std::to_string(ik.position_error * 1000.0) + " mm)";
    return false;
  }
  const controllers::LoopResult move = controllers::move_arm_to(robot, ik.q);
  if (!move.ok()) {
    why = std::string("arm motion: ") + controllers::to_string(move.outcome) + ": " + move.detail;
    return false;
  }
  return true;
}

// false, with a note, when the arm did not come back
bool back_to(hal::Robot& robot, const Eigen::VectorXd& aligned_q, const std::string& tag, VisionEvaluation& e) {
  const controllers::LoopResult back = controllers::move_arm_to(robot, aligned_q);
  if (back.ok()) return true;
  e.notes.push_back(tag + "the arm did not come back to the aligned view from a closer look (" + controllers::to_string(back.outcome) + ": " +
                    back.detail + "): no more looks, no sweep");
  return false;
}

struct Readers {
  const vision::LabelReader& with_catalog;
  const vision::LabelReader& plain;  // without the catalog: a closer view's (until two readings agree)
};

// what the closer looks of one seed share: the robot, the aligned view they start from, and
// its plane
struct LookContext {
  hal::Robot& robot;
  const kinematics::ArmModel& arm;
  const hal::StereoCalibration& calibration;
  const vision::PlaneEstimate& plane;
  const Readers& readers;
  const VisionEvaluationOptions& options;
  std::uint64_t seed;
  std::string tag;
  Eigen::VectorXd aligned_q;
  Eigen::Isometry3d base_T_ee;
  bool moved = false;  // the arm has left the aligned view
};

enum class LookOutcome { read, unreached, nothing_seen, arm_lost };

struct CloserReading {
  vision::LabelReading with_catalog, plain;
};

// one closer view, from the aligned joints, `distance` in front of the label seen at
// `centre` (`depth` away now); the label seen nearest the principal point there (its centre
// within half the label's expected smaller side) read with both readers
LookOutcome look_from(LookContext& look, const vision::LabelQuad& label, cv::Point2f centre, double depth, double distance,
                      const std::string& view_name, VisionEvaluation& e, CloserReading& out) {
  if (look.moved && !back_to(look.robot, look.aligned_q, look.tag, e)) return LookOutcome::arm_lost;
  look.moved = true;
  std::string why;
  const Eigen::Isometry3d goal =
      look.base_T_ee * vision::closer_look_motion(look.plane, look.calibration, Eigen::Vector2d(centre.x, centre.y), distance);
  if (!move_camera_to(look.robot, look.arm, goal, look.calibration.end_effector_frame, why)) {
    spdlog::debug("{}closer look at ({:.0f}, {:.0f}) from {:.3f} m: {}", look.tag, centre.x, centre.y, distance, why);
    return LookOutcome::unreached;
  }
  const StereoPair close = capture_pair(look.robot);
  const cv::Mat still = capture_still(look.robot, look.options.reading_readout, close);
  if (look.options.save_views) {
    save_view(*look.options.save_views, look.seed, view_name, close.left);
    if (still.cols != close.left.cols) save_view(*look.options.save_views, look.seed, view_name + "_still", still);
  }
  const cv::Point2f principal(static_cast<float>(look.calibration.left.K(0, 2)), static_cast<float>(look.calibration.left.K(1, 2)));
  int nearest = -1;
  double best = 0.5 * depth / distance * std::min(vision::label_width(label), vision::label_height(label));
  const std::vector<vision::LabelQuad> seen = vision::segment_labels(close.left);
  for (std::size_t j = 0; j < seen.size(); ++j) {
    const cv::Point2f c = 0.25f * (seen[j].corners[0] + seen[j].corners[1] + seen[j].corners[2] + seen[j].corners[3]);
    const double d = std::hypot(c.x - principal.x, c.y - principal.y);
    if (d < best) {
      best = d;
      nearest = static_cast<int>(j);
    }
  }
  if (nearest < 0) {
    spdlog::debug("{}closer look at ({:.0f}, {:.0f}) from {:.3f} m: no label near the image centre", look.tag, centre.x, centre.y, distance);
    return LookOutcome::nothing_seen;
  }
  // found in the video frame, read in the still taken where it was
  const vision::LabelQuad there = vision::finer_quad(seen[static_cast<std::size_t>(nearest)], still.cols / close.left.cols);
  auto start = std::chrono::steady_clock::now();
  out.with_catalog = look.readers.with_catalog.read(still, there);
  e.ocr_milliseconds += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  start = std::chrono::steady_clock::now();
  out.plain = look.readers.plain.read(still, there);
  e.plain_ocr_milliseconds += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  ++e.ocr_labels;
  ++e.plain_ocr_labels;
  return LookOutcome::read;
}

// the labels of the aligned view whose text is too small read again, each from a view as
// close as it needs (vision::closer_look_distance) that the arm reaches, without the catalog
// until two readings agree (vision::closer_view_reader_parameters). Where the closer view
// reads another call number than the aligned view, a second view 0.02 m nearer (or farther,
// at the least distance) breaks the tie: of the three readings the one nearest the other two,
// each weighed by its view's scale, stands (two that agree outvote the third), a tie going
// to the first closer view's. A closer reading replaces the aligned view's unless it read
// nothing where the aligned view read something. The arm comes back to the aligned view after; false (with a note) when it
// did not.
bool closer_looks(hal::Robot& robot, const kinematics::ArmModel& arm, const hal::StereoCalibration& calibration,
                  const StereoPair& aligned, int fineness, const std::vector<vision::LabelQuad>& found, const Readers& readers,
                  std::uint64_t seed, const VisionEvaluationOptions& options, VisionEvaluation& e,
                  std::vector<vision::LabelReading>& readings, std::vector<vision::LabelReading>& plains) {
  const std::string tag = "seed " + std::to_string(seed) + ": ";
  vision::PlaneParameters plane_parameters;
  plane_parameters.seed = seed;
  const vision::PlaneEstimate plane = vision::estimate_label_plane(aligned.left, aligned.right, calibration, plane_parameters);
  if (!plane.valid) {
    e.notes.push_back(tag + "no plane in the aligned view: no closer looks");
    return true;
  }
  const Eigen::VectorXd aligned_q = robot.arm->joint_state().position;
  LookContext look{robot, arm, calibration, plane, readers, options, seed, tag, aligned_q,
                   arm.forward(aligned_q, calibration.end_effector_frame)};
  const vision::CloserLookParameters& p = options.closer_look;
  for (std::size_t i = 0; i < found.size(); ++i) {
    const vision::LabelQuad& label = found[i];
    const cv::Point2f centre = 0.25f * (label.corners[0] + label.corners[1] + label.corners[2] + label.corners[3]);
    const std::optional<double> seen_at = vision::plane_depth_at(plane, calibration, Eigen::Vector2d(centre.x, centre.y));
    if (!seen_at) continue;
    const double depth = *seen_at;
    const std::optional<double> distance = vision::closer_look_distance(plains[i], depth, p, fineness);
    if (!distance) continue;
    // each look starts from the aligned view: a joint path from one close view to the next
    // can swing the hand into the books. A view the arm does not reach (the hand against a
    // book that stands out) is tried again from farther, while that is still closer
    CloserReading first;
    LookOutcome outcome = LookOutcome::unreached;
    double from = *distance;
    while (from < depth) {
      outcome = look_from(look, label, centre, depth, from, fmt::format("closer{:02d}", i), e, first);
      if (outcome != LookOutcome::unreached) break;
      from += p.back_off;
    }
    if (outcome == LookOutcome::arm_lost) return false;
    if (outcome != LookOutcome::read) {
      ++e.closer_looks_missed;
      continue;
    }
    ++e.closer_looks;
    // where the closer view reads another call number than the aligned view, a second
    // closer view; the reading nearest the others stands (vision::median_reading), a tie
    // going to the first closer view. The reading with the catalog is the first closer view's.
    // Each view's reading counts as the scale it saw the label at, one over its distance
    std::vector<vision::LabelReading> views = {plains[i], first.plain};
    std::vector<double> scales = {1.0 / depth, 1.0 / from};
    if (first.plain.as_read() != plains[i].as_read()) {
      const double nearer = from - p.tie_step;
      const double second_from = nearer >= p.min_distance ? nearer : from + p.tie_step;
      CloserReading second;
      outcome = look_from(look, label, centre, depth, second_from, fmt::format("closer{:02d}b", i), e, second);
      if (outcome == LookOutcome::arm_lost) return false;
      if (outcome == LookOutcome::read) {
        ++e.closer_tie_looks;
        views.push_back(std::move(second.plain));
        scales.push_back(1.0 / second_from);
      }
    }
    vision::LabelReading plain = views[vision::median_reading(views, 1, scales)];
    spdlog::debug("{}closer look at ({:.0f}, {:.0f}) from {:.3f} m (text {:.1f} px in the image read): read '{}' for '{}' (text {:.1f} px; second view '{}'), catalog '{}' for '{}'",
                  tag, centre.x, centre.y, from, plains[i].text_height, first.plain.as_read(), plains[i].as_read(), first.plain.text_height,
                  views.size() > 2 ? views[2].as_read() : "-", first.with_catalog.catalog_entry.value_or("-"), readings[i].catalog_entry.value_or("-"));
    if (first.with_catalog.catalog_entry || !readings[i].catalog_entry) readings[i] = std::move(first.with_catalog);
    if (plain.call_number || !plains[i].call_number) plains[i] = std::move(plain);
  }
  return !look.moved || back_to(robot, aligned_q, tag, e);
}

// one seed: arrive off parallel, estimate the plane, align, read; then sweep along the shelf
void evaluate_seed(const scene::SceneDescription& scene, const VisionEvaluationOptions& options, std::uint64_t seed,
                   vision::OcrEngine& engine, VisionEvaluation& e) {
  const scene::World truth = scene::build_world(scene, seed);
  hal::BackendRegistry registry;
  sim::register_sim_backend(registry);
  YAML::Node config(YAML::NodeType::Map);
  if (options.scene) config["scene"] = options.scene->string();
  if (!options.gl.empty()) config["gl"] = options.gl;
  config["seed"] = seed;
  RobotSession session(registry.create("sim", config));
  hal::Robot& robot = session.robot;
  robot.start();
  if (robot.read_all(robot.clock->now(), hal::Duration(0.002)) != hal::ReturnStatus::ok) throw RuntimeError("the robot's first read failed");
  const kinematics::ArmModel arm = kinematics::librarian_arm_model();
  const hal::StereoCalibration calibration = robot.camera->calibration();
  const std::string tag = "seed " + std::to_string(seed) + ": ";

  // arrival: the view at the working distance, turned off parallel by a seeded angle
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> off(-options.misalignment, options.misalignment);
  const double yaw = off(random) / kDegrees, pitch = off(random) / kDegrees;
  const Eigen::Vector3d target = label_row_target(truth.library, scene);
  const Eigen::Isometry3d camera_goal =
      controllers::look_at_from_base(target, options.working_distance, robot.base->odometry().pose) *
      Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX());
  std::string why;
  if (!move_camera_to(robot, arm, camera_goal, kinematics::frames::kCamera, why)) {
    e.notes.push_back(tag + why);
    return;
  }
  StereoPair arrival = capture_pair(robot);
  if (options.save_views) save_view(*options.save_views, seed, "arrival", arrival.left);

  // the plane, and the alignment it gives
  const Eigen::Isometry3d world_T_arrival = world_T_left(robot, arm, calibration);
  const std::vector<TruthLabel> arrival_labels = visible_labels(truth.library, world_T_arrival, calibration.left, 0.0);
  vision::PlaneParameters plane_parameters;
  plane_parameters.seed = seed;
  const vision::PlaneEstimate plane = vision::estimate_label_plane(arrival.left, arrival.right, calibration, plane_parameters);
  if (!plane.valid || arrival_labels.empty()) {
    e.notes.push_back(tag + "no plane estimate (" + std::to_string(plane.correspondences) + " matches, " +
                      std::to_string(plane.inliers) + " on the plane)");
    return;
  }
  const Eigen::Vector3d normal_world = true_book_normal(truth.library, arrival_labels);
  const Eigen::Vector3d normal_camera = world_T_arrival.linear().transpose() * normal_world;
  e.plane_errors.push_back(std::acos(std::clamp(plane.normal.dot(normal_camera), -1.0, 1.0)) * kDegrees);
  spdlog::debug("{}plane {:.2f} deg off the truth, rows {}-{}, {} of {} matches on it ({} on labels), rms {:.1f} mm; normal ({:.4f}, {:.4f}, {:.4f}), true ({:.4f}, {:.4f}, {:.4f})", tag, e.plane_errors.back(),
                plane.region.y, plane.region.y + plane.region.height, plane.inliers, plane.correspondences, plane.patch_points, plane.rms_residual * 1000.0,
                plane.normal.x(), plane.normal.y(), plane.normal.z(), normal_camera.x(), normal_camera.y(), normal_camera.z());
  const Eigen::Isometry3d base_T_ee = arm.forward(robot.arm->joint_state().position, calibration.end_effector_frame);
  const Eigen::Isometry3d motion = vision::alignment_motion(plane, calibration, options.working_distance);
  if (!move_camera_to(robot, arm, base_T_ee * motion, calibration.end_effector_frame, why)) {
    e.notes.push_back(tag + "alignment: " + why);
    return;
  }
  const Eigen::Isometry3d world_T_aligned = world_T_left(robot, arm, calibration);
  e.aligned_tilts.push_back(std::acos(std::clamp(-world_T_aligned.linear().col(2).dot(normal_world), -1.0, 1.0)) * kDegrees);

  // segmentation and OCR of the aligned view
  const StereoPair aligned = capture_pair(robot);
  // the labels are found in the video frame and read in a still taken where it was
  const cv::Mat still = capture_still(robot, options.reading_readout, aligned);
  const int fineness = still.cols / aligned.left.cols;
  if (options.save_views) {
    save_view(*options.save_views, seed, "aligned", aligned.left);
    if (fineness > 1) save_view(*options.save_views, seed, "aligned_still", still);
  }
  const std::vector<TruthLabel> labels = visible_labels(truth.library, world_T_aligned, calibration.left, 1.0);
  // labels in the image but within a pixel of its edge are neither wanted nor wrong: a quad
  // found on one is left out of the score (a benchmark's "don't care")
  std::vector<TruthLabel> at_edge;
  for (TruthLabel& label : visible_labels(truth.library, world_T_aligned, calibration.left, 0.0)) {
    const bool scored = std::any_of(labels.begin(), labels.end(), [&](const TruthLabel& l) { return l.book == label.book; });
    if (!scored) at_edge.push_back(std::move(label));
  }
  const std::vector<vision::LabelQuad> found = vision::segment_labels(aligned.left);
  std::vector<std::string> catalog_numbers;
  for (const scene::GeneratedBook& book : truth.library.books) catalog_numbers.push_back(book.call_number);
  const std::vector<std::string> catalog_in_order = lcc::in_shelf_order(catalog_numbers);
  const lcc::CatalogIndex catalog(std::move(catalog_numbers));
  // "as read" is the OCR alone, as a reader without the catalog has it; "with catalog" is
  // how the robot reads (its retries stop once the catalog takes an entry clearly), each
  // label alone; "with the shelf order" adds what the order of its neighbours says
  const vision::LabelReader plain_reader(engine);
  // a closer view's reading without the catalog stops at two readings that agree, not at a
  // sure one (vision::closer_view_reader_parameters)
  const vision::LabelReader closer_plain_reader(engine, vision::closer_view_reader_parameters());
  vision::LabelReader reader(engine);
  reader.set_catalog(&catalog);
  std::vector<vision::LabelReading> readings, plains;
  for (const vision::LabelQuad& label : found) {
    const vision::LabelQuad there = vision::finer_quad(label, fineness);
    auto start = std::chrono::steady_clock::now();
    readings.push_back(reader.read(still, there));
    e.ocr_milliseconds += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    start = std::chrono::steady_clock::now();
    plains.push_back(plain_reader.read(still, there));
    e.plain_ocr_milliseconds += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  }
  e.ocr_labels += static_cast<int>(found.size());
  e.plain_ocr_labels += static_cast<int>(found.size());
  const bool arm_back =
      !options.closer_looks || closer_looks(robot, arm, calibration, aligned, fineness, found, {reader, closer_plain_reader}, seed, options, e, readings, plains);
  std::vector<std::optional<std::string>> placed(found.size());
  for (const std::vector<std::size_t>& row : shelf_rows(found)) {
    std::vector<std::optional<std::string>> matched;
    for (std::size_t i : row) matched.push_back(readings[i].catalog_entry);
    const std::vector<std::optional<std::string>> entries = lcc::entries_from_shelf_order(matched, catalog_in_order);
    for (std::size_t k = 0; k < row.size(); ++k) placed[row[k]] = entries[k];
  }
  std::vector<bool> used(labels.size(), false);
  e.true_labels += static_cast<int>(labels.size());
  e.segmented += static_cast<int>(found.size());
  for (std::size_t i = 0; i < found.size(); ++i) {
    const vision::LabelQuad& label = found[i];
    const int t = best_match(corners_of(label), labels, 0.7);
    if (t < 0 && best_match(corners_of(label), at_edge, 0.7) >= 0) {
      spdlog::debug("{}segmented label at ({:.0f}, {:.0f}) is a label at the image's edge: not scored", tag, label.corners[0].x, label.corners[0].y);
      --e.segmented;
      continue;
    }
    if (t < 0 || used[static_cast<std::size_t>(t)]) {
      spdlog::debug("{}segmented label at ({:.0f}, {:.0f}) matches no true label", tag, label.corners[0].x, label.corners[0].y);
      continue;
    }
    used[static_cast<std::size_t>(t)] = true;
    ++e.matched;
    const vision::LabelReading& reading = readings[i];
    const vision::LabelReading& plain = plains[i];
    const std::string& true_text = truth.library.books[labels[static_cast<std::size_t>(t)].book].call_number;
    const std::string& identified = placed[i] ? *placed[i] : reading.text();
    spdlog::debug("{}label at ({:.0f}, {:.0f}): true '{}', read '{}' (lines '{}'), catalog '{}' (from '{}'), confidence {:.2f} (as read {:.2f}), text {:.1f} px in the image read{}", tag,
                  label.corners[0].x, label.corners[0].y, true_text, plain.as_read(), fmt::join(plain.lines, "|"),
                  reading.catalog_entry.value_or("-"), reading.as_read(), reading.confidence, plain.confidence, plain.text_height,
                  placed[i] != reading.catalog_entry ? ", by the shelf order '" + identified + "'" : std::string());
    e.as_read.add(character_errors(plain.as_read(), true_text));
    e.with_catalog.add(character_errors(reading.text(), true_text));
    e.with_shelf_order.add(character_errors(identified, true_text));
  }
  for (std::size_t t = 0; t < labels.size(); ++t) {
    if (!used[t]) spdlog::debug("{}missed the label of '{}' at ({:.0f}, {:.0f})", tag, truth.library.books[labels[t].book].call_number, labels[t].corners[0].x, labels[t].corners[0].y);
  }
  if (options.sweep_seconds <= 0.0 || !arm_back) return;

  // the tracking experiment: the base carries the camera along the shelf
  const Eigen::Vector3d right = (world_T_base(robot.base->odometry().pose).inverse().linear() * world_T_aligned.linear().col(0));
  const Eigen::Vector2d direction = Eigen::Vector2d(right.x(), right.y()).normalized();
  const hal::Twist2d twist{options.sweep_speed * direction.x(), options.sweep_speed * direction.y(), 0.0};
  vision::VisionPipeline pipeline(engine);
  pipeline.set_catalog(&catalog);
  std::map<std::size_t, std::set<int>> ids_of_book;
  std::map<std::size_t, int> frames_in_view;
  std::set<std::size_t> swept;
  const double frame_period = 1.0 / options.frame_rate;
  double next_frame = 0.0;
  const Eigen::VectorXd hold = Eigen::VectorXd::Zero(robot.arm->dof());
  std::string failure;
  const controllers::LoopResult sweep = controllers::run_arm_velocity_loop(
      robot,
      [&](const hal::JointState&, double elapsed) -> std::optional<Eigen::VectorXd> {
        if (elapsed >= options.sweep_seconds) return std::nullopt;
        if (robot.base->set_twist_command(twist) != hal::ReturnStatus::ok) {
          failure = "the base rejected the sweep's twist";
          return std::nullopt;
        }
        if (elapsed + 1e-9 < next_frame) return hold;
        next_frame += frame_period;
        if (robot.camera->grab() != hal::ReturnStatus::ok) {
          failure = "the camera failed to grab";
          return std::nullopt;
        }
        cv::Mat left;
        robot.camera->retrieve(hal::CameraSide::left, left);
        if (options.save_views) save_view(*options.save_views, seed, fmt::format("sweep{:05d}", e.frames), left);
        const std::vector<vision::TrackedLabel>& tracked = pipeline.process(left);
        e.segmentation_tracking_milliseconds += pipeline.last_timings().segmentation + pipeline.last_timings().tracking;
        ++e.frames;
        const std::vector<TruthLabel> in_view = visible_labels(truth.library, world_T_left(robot, arm, calibration), calibration.left, 4.0);
        for (const TruthLabel& label : in_view) {
          swept.insert(label.book);
          ++frames_in_view[label.book];
        }
        for (const vision::TrackedLabel& label : tracked) {
          const int t = best_match(corners_of(label.track.label), in_view, 0.5);
          if (t < 0) continue;
          auto& ids = ids_of_book[in_view[static_cast<std::size_t>(t)].book];
          if (!ids.empty() && !ids.count(label.track.id)) {
            spdlog::debug("{}frame {}: '{}' now under id {} (state {}, seen {}, at {:.1f},{:.1f} {:.1f}x{:.1f})", tag, e.frames,
                          truth.library.books[in_view[static_cast<std::size_t>(t)].book].call_number, label.track.id,
                          static_cast<int>(label.track.state), label.track.frames_seen, label.track.label.corners[0].x,
                          label.track.label.corners[0].y, label.track.label.corners[1].x - label.track.label.corners[0].x,
                          label.track.label.corners[3].y - label.track.label.corners[0].y);
          }
          ids.insert(label.track.id);
        }
        return hold;
      },
      0.002, options.sweep_seconds + 5.0);
  robot.base->set_twist_command({});
  if (!failure.empty() || !sweep.ok()) {
    e.notes.push_back(tag + "sweep stopped: " + (failure.empty() ? sweep.detail : failure));
  }
  e.swept_books += static_cast<int>(swept.size());
  for (std::size_t book : swept) {
    const auto ids = ids_of_book.find(book);
    if (ids == ids_of_book.end()) {
      spdlog::debug("{}sweep: never located '{}' ({} frames in view)", tag, truth.library.books[book].call_number, frames_in_view[book]);
      continue;
    }
    ++e.located;
    if (ids->second.size() != 1) {
      spdlog::debug("{}sweep: '{}' ({} frames in view) under ids {}", tag, truth.library.books[book].call_number, frames_in_view[book],
                    fmt::join(ids->second, ","));
      continue;
    }
    ++e.tracked;
    const auto& history = pipeline.history();
    const auto label = history.find(*ids->second.begin());
    e.sweep.add(label == history.end() || !label->second.reading
                    ? static_cast<int>(truth.library.books[book].call_number.size())
                    : character_errors(label->second.reading->text(), truth.library.books[book].call_number));
  }
}

double mean(const std::vector<double>& values) {
  double sum = 0.0;
  for (double v : values) sum += v;
  return values.empty() ? 0.0 : sum / static_cast<double>(values.size());
}

double maximum(const std::vector<double>& values) {
  return values.empty() ? 0.0 : *std::max_element(values.begin(), values.end());
}

}  // namespace

void OcrScore::add(int errors) {
  ++read;
  wrong_characters += errors;
  if (errors == 0) {
    ++read_fully;
  } else if (errors <= 2) {
    ++one_or_two_wrong;
  } else {
    ++more_wrong;
  }
}

nlohmann::json OcrScore::to_json() const {
  const auto share = [&](int part) { return read ? static_cast<double>(part) / read : 0.0; };
  return {{"labels", read}, {"read_fully", share(read_fully)}, {"one_or_two_wrong", share(one_or_two_wrong)},
          {"more_wrong", share(more_wrong)}, {"wrong_characters_per_label", read ? static_cast<double>(wrong_characters) / read : 0.0}};
}

int character_errors(const std::string& read, const std::string& truth) {
  // the plain edit distance: every confusion costs a whole character here
  return static_cast<int>(std::lround(lcc::ocr_edit_cost(read, truth, 1.0)));
}

VisionEvaluation evaluate_vision(const VisionEvaluationOptions& options) {
  if (options.last_seed < options.first_seed) throw InputError("--seeds: the range A..B must have A <= B");
  if (!(options.working_distance > 0.1 && options.working_distance < 1.5)) throw InputError("--distance must be in (0.1, 1.5) m");
  if (options.sweep_seconds > 0.0 && !(options.frame_rate > 0.0 && options.frame_rate <= 100.0)) {
    throw InputError("--fps must be in (0, 100]");
  }
  const scene::SceneDescription scene = scene::load_scene_or_default(options.scene);
  if (!options.gl.empty()) sim::parse_gl_backend(options.gl);
  if (options.save_views) {
    std::error_code error;
    std::filesystem::create_directories(*options.save_views, error);
    if (error || !std::filesystem::is_directory(*options.save_views, error)) {
      throw InputError(options.save_views->string() + ": --save-views cannot be made a folder (" + error.message() + ")");
    }
  }
  const std::unique_ptr<vision::OcrEngine> engine = vision::make_ocr_engine(options.engine);
  VisionEvaluation evaluation;
  for (std::uint64_t seed = options.first_seed; seed <= options.last_seed; ++seed) {
    spdlog::info("eval-vision: seed {}", seed);
    evaluate_seed(scene, options, seed, *engine, evaluation);
  }
  return evaluation;
}

nlohmann::json to_json(const VisionEvaluation& e) {
  const auto share = [](int part, int whole) { return whole ? static_cast<double>(part) / whole : 0.0; };
  nlohmann::json ocr = {{"as_read", e.as_read.to_json()},
                        {"with_catalog", e.with_catalog.to_json()},
                        {"with_catalog_and_shelf_order", e.with_shelf_order.to_json()},
                        {"ms_per_label", e.ocr_labels ? e.ocr_milliseconds / e.ocr_labels : 0.0},
                        {"ms_per_label_as_read", e.plain_ocr_labels ? e.plain_ocr_milliseconds / e.plain_ocr_labels : 0.0},
                        {"closer_looks", e.closer_looks},
                        {"closer_looks_missed", e.closer_looks_missed},
                        {"closer_tie_looks", e.closer_tie_looks}};
  return {
      {"segmentation", {{"true_labels", e.true_labels}, {"segmented", e.segmented}, {"matched", e.matched},
                        {"precision", e.precision()}, {"recall", e.recall()}}},
      {"ocr", ocr},
      {"plane", {{"views", e.plane_errors.size()}, {"normal_error_deg_mean", mean(e.plane_errors)},
                 {"normal_error_deg_max", maximum(e.plane_errors)}, {"aligned_tilt_deg_mean", mean(e.aligned_tilts)},
                 {"aligned_tilt_deg_max", maximum(e.aligned_tilts)}}},
      {"tracking", {{"books", e.swept_books}, {"located", e.located}, {"tracked_one_id", e.tracked},
                    {"tracked_fraction", share(e.tracked, e.swept_books)}, {"frames", e.frames},
                    {"segmentation_tracking_ms_per_frame", e.frames ? e.segmentation_tracking_milliseconds / e.frames : 0.0},
                    {"ocr", e.sweep.to_json()}}},
      {"notes", e.notes}};
}

std::string format_table(const VisionEvaluation& e, const std::string& engine) {
  const auto share = [](int part, int whole) { return whole ? static_cast<double>(part) / whole : 0.0; };
  const auto per_label = [](const OcrScore& s) { return s.read ? static_cast<double>(s.wrong_characters) / s.read : 0.0; };
  std::string out;
  const auto row = [&](const std::string& name, const std::string& ours, const std::string& papers) {
    out += fmt::format("{:<50} {:<22} {}\n", name, ours, papers);
  };
  const auto ratio = [&](int part, int whole) { return fmt::format("{:.3f} ({}/{})", share(part, whole), part, whole); };
  row("measure", "ours", "papers");
  row("segmentation precision", ratio(e.matched, e.segmented), "-");
  row("segmentation recall", ratio(e.matched, e.true_labels), "-");
  row("books tracked under one id (sweep)", ratio(e.tracked, e.swept_books), "0.91 (22/24)");
  for (const auto& [name, score] : {std::pair<std::string, const OcrScore*>{"as read", &e.as_read},
                                    {"with catalog", &e.with_catalog},
                                    {"with catalog and order", &e.with_shelf_order}}) {
    row("labels read fully, " + engine + ", " + name, ratio(score->read_fully, score->read), "0.50");
    row("  with 1-2 wrong characters", ratio(score->one_or_two_wrong, score->read), "0.30");
    row("  with more wrong", ratio(score->more_wrong, score->read), "0.20");
    row("  wrong characters per label", fmt::format("{:.3f}", per_label(*score)), "1.3");
  }
  row("books read fully over the sweep", ratio(e.sweep.read_fully, e.sweep.read), "-");
  row("plane normal error, deg (mean / max)", fmt::format("{:.2f} / {:.2f}", mean(e.plane_errors), maximum(e.plane_errors)), "-");
  row("camera off parallel after alignment, deg", fmt::format("{:.2f} / {:.2f}", mean(e.aligned_tilts), maximum(e.aligned_tilts)), "-");
  row("segmentation + tracking, ms/frame", fmt::format("{:.2f}", e.frames ? e.segmentation_tracking_milliseconds / e.frames : 0.0), "42");
  row("labels read again from closer (missed; second views)", fmt::format("{} ({}; {})", e.closer_looks, e.closer_looks_missed, e.closer_tie_looks), "-");
  row("OCR, ms/label, with catalog / as read",
      fmt::format("{:.1f} / {:.1f}", e.ocr_labels ? e.ocr_milliseconds / e.ocr_labels : 0.0,
                  e.plain_ocr_labels ? e.plain_ocr_milliseconds / e.plain_ocr_labels : 0.0),
      "130");
  for (const std::string& note : e.notes) out += "note: " + note + "\n";
  return out;
}

std::function<int()> add_eval_vision_command(CLI::App& app) {
  auto options = std::make_shared<VisionEvaluationOptions>();
  auto scene = std::make_shared<std::string>();
  auto seeds = std::make_shared<std::string>("1..1");
  auto json = std::make_shared<bool>(false);
  CLI::App* command = app.add_subcommand(
      "eval-vision",
      "Render views of generated bookcases, run the vision pipeline and score it against the ground truth: segmentation, "
      "OCR, the plane estimate and alignment, and the papers' tracking sweep. Prints a table beside the papers' figures.");
  command->add_option("--scene", *scene, "Scene YAML file (default: the built-in default scene)");
  command->add_option("--seeds", *seeds, "Seeds A..B of the generated bookcases (default 1..1)");
  command->add_option("--engine", options->engine, "OCR engine")->check(CLI::IsMember(vision::ocr_engine_names()));
  command->add_option("--distance", options->working_distance, "Working distance from camera to books, m (default 0.30)");
  command->add_option("--misalignment", options->misalignment, "Largest arrival angle off parallel, degrees (default 6)")
      ->check(CLI::Range(0.0, 30.0));
  command->add_option("--sweep-seconds", options->sweep_seconds, "Length of the tracking sweep, s (default 80; 0 skips it)")
      ->check(CLI::NonNegativeNumber);
  command->add_option("--sweep-speed", options->sweep_speed, "Speed of the sweep, m/s (default 0.01)")->check(CLI::PositiveNumber);
  command->add_option("--fps", options->frame_rate, "Frames per second seen in the sweep (default 24)");
  command->add_option("--gl", options->gl, "Off-screen GL backend: osmesa or egl")->check(CLI::IsMember({"osmesa", "egl"}));
  auto single_view = std::make_shared<bool>(false);
  command->add_flag("--no-closer-looks", *single_view,
                    "Read every label from the aligned view only (by default, labels whose text lines are under 9.5 px high "
                    "in the video frame are read again from a view as close as 0.16 m)");
  auto readout = std::make_shared<std::string>("full");
  command->add_option("--readout", *readout,
                      "The camera read-out labels are read from: full, a still of the full read-out (the scene's "
                      "camera.full_readout_factor times the video frame's pixels each way, 2 by default) taken where the video "
                      "frame was, the camera held still; decimated, the video frame itself, as the papers read (default full). "
                      "Labels are found in the video frame either way")
      ->check(CLI::IsMember({"full", "decimated"}));
  command->add_flag("--json", *json, "Print the figures as JSON instead of a table");
  auto save = std::make_shared<std::string>();
  command->add_option("--save-views", *save, "Write each seed's arrival, aligned, closer and sweep left images to this folder");
  return [options, scene, seeds, json, save, single_view, readout] {
    if (!scene->empty()) options->scene = *scene;
    options->reading_readout = *readout == "full" ? hal::Readout::full : hal::Readout::decimated;
    options->closer_looks = !*single_view;
    if (!save->empty()) options->save_views = *save;
    const SeedRange range = parse_seed_range(*seeds, "--seeds");
    options->first_seed = range.first;
    options->last_seed = range.last;
    const VisionEvaluation evaluation = evaluate_vision(*options);
    if (*json) {
      std::cout << to_json(evaluation).dump(2) << std::endl;
    } else {
      std::cout << format_table(evaluation, options->engine);
    }
    return static_cast<int>(kSuccess);
  };
}

}  // namespace librarian::app
