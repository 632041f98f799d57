#include "librarian/tasks/shelf_reading.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>

#include "librarian/common/error.h"
#include "librarian/controllers/control_loop.h"
#include "librarian/controllers/joint_motion.h"
#include "librarian/tasks/camera_motion.h"
#include "librarian/tasks/target_identification.h"

namespace librarian::tasks {
namespace {

using Clock = std::chrono::steady_clock;

double milliseconds_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// the readers of one view: against the catalog, and without it
struct Readers {
  const vision::LabelReader& with_catalog;
  const vision::LabelReader& plain;
};

// `label` read in `still` by both readers, with their costs
void read_label(const Readers& readers, const cv::Mat& still, const vision::LabelQuad& label, ReadingStats& stats,
                vision::LabelReading& with_catalog, vision::LabelReading& plain) {
  auto start = Clock::now();
  with_catalog = readers.with_catalog.read(still, label);
  stats.ocr_milliseconds += milliseconds_since(start);
  start = Clock::now();
  plain = readers.plain.read(still, label);
  stats.plain_ocr_milliseconds += milliseconds_since(start);
  ++stats.ocr_labels;
  ++stats.plain_ocr_labels;
}

// what the closer looks of one view share: the robot, the aligned view they start from and
// its plane
struct LookContext {
  hal::Robot& robot;
  const kinematics::ArmModel& arm;
  const hal::StereoCalibration& calibration;
  const vision::PlaneEstimate& plane;
  const Readers& readers;
  const ShelfReadingOptions& options;
  ReadingStats& stats;
  ShelfReadingObserver& observer;
  Eigen::VectorXd aligned_q;
  Eigen::Isometry3d base_T_ee;
  bool moved = false;  // the arm has left the aligned view
};

enum class LookOutcome { read, unreached, nothing_seen, arm_lost };

struct CloserReading {
  vision::LabelReading with_catalog, plain;
};

// false, with a note, when the arm did not come back
bool back_to_aligned(LookContext& look) {
  const controllers::LoopResult back = controllers::move_arm_to(look.robot, look.aligned_q);
  if (back.ok()) return true;
  look.stats.notes.push_back("the arm did not come back to the aligned view from a closer look (" +
                             std::string(controllers::to_string(back.outcome)) + ": " + back.detail +
                             "): no more looks, no sweep");
  return false;
}

// the label seen nearest the principal point (its centre within half the label's expected
// smaller side, the label scaled from `depth` to `distance`), or -1
int label_at_centre(const std::vector<vision::LabelQuad>& seen, const hal::CameraIntrinsics& left,
                    const vision::LabelQuad& label, double depth, double distance) {
  const cv::Point2f principal(static_cast<float>(left.K(0, 2)), static_cast<float>(left.K(1, 2)));
  int nearest = -1;
  double best = 0.5 * depth / distance * std::min(vision::label_width(label), vision::label_height(label));
  for (std::size_t j = 0; j < seen.size(); ++j) {
    const cv::Point2f c = vision::label_centre(seen[j]);
    const double d = std::hypot(c.x - principal.x, c.y - principal.y);
    if (d < best) {
      best = d;
      nearest = static_cast<int>(j);
    }
  }
  return nearest;
}

// one closer view, from the aligned joints, `distance` in front of the label seen at
// `centre` (`depth` away now); the label seen nearest the principal point there read with
// both readers
LookOutcome look_from(LookContext& look, const vision::LabelQuad& label, cv::Point2f centre, double depth,
                      double distance, const std::string& view_name, CloserReading& out) {
  if (look.moved && !back_to_aligned(look)) return LookOutcome::arm_lost;
  look.moved = true;
  const Eigen::Isometry3d goal =
      look.base_T_ee *
      vision::closer_look_motion(look.plane, look.calibration, Eigen::Vector2d(centre.x, centre.y), distance);
  const MoveResult move = move_frame_to(look.robot, look.arm, goal, look.calibration.end_effector_frame);
  if (!move.ok) {
    spdlog::debug("closer look at ({:.0f}, {:.0f}) from {:.3f} m: {}", centre.x, centre.y, distance, move.why);
    return LookOutcome::unreached;
  }
  const StereoPair close = capture_pair(look.robot);
  const cv::Mat still = capture_still(look.robot, look.options.reading_readout, close);
  look.observer.on_view(view_name, close.left.clone());
  if (still.cols != close.left.cols) look.observer.on_view(view_name + "_still", still.clone());
  const std::vector<vision::LabelQuad> seen = vision::segment_labels(close.left);
  const int nearest = label_at_centre(seen, look.calibration.left, label, depth, distance);
  if (nearest < 0) {
    spdlog::debug("closer look at ({:.0f}, {:.0f}) from {:.3f} m: no label near the image centre", centre.x, centre.y,
                  distance);
    return LookOutcome::nothing_seen;
  }
  // found in the video frame, read in the still taken where it was
  const vision::LabelQuad there =
      vision::finer_quad(seen[static_cast<std::size_t>(nearest)], still.cols / close.left.cols);
  read_label(look.readers, still, there, look.stats, out.with_catalog, out.plain);
  return LookOutcome::read;
}

// the first closer view of a label that the arm reaches: a view it does not reach (the hand
// against a book that stands out) is tried again from farther, while that is still closer
LookOutcome first_look(LookContext& look, const vision::LabelQuad& label, cv::Point2f centre, double depth,
                       double& from, const std::string& name, CloserReading& first) {
  LookOutcome outcome = LookOutcome::unreached;
  while (from < depth) {
    outcome = look_from(look, label, centre, depth, from, name, first);
    if (outcome != LookOutcome::unreached) break;
    from += look.options.closer_look.back_off;
  }
  return outcome;
}

// one label too small in the aligned view, read again from closer. Each look starts from the
// aligned view: a joint path from one close view to the next can swing the hand into the
// books. Where the closer view reads another call number than the aligned view, a second
// view 0.02 m nearer (or farther, at the least distance) breaks the tie: of the three
// readings the one nearest the other two, each weighed by its view's scale (one over its
// distance), stands, a tie going to the first closer view's. The reading with the catalog is
// the first closer view's. A closer reading replaces the aligned view's unless it read
// nothing where the aligned view read something. false when the arm was lost.
bool read_closer(LookContext& look, std::size_t i, const vision::LabelQuad& label, vision::LabelReading& reading,
                 vision::LabelReading& plain_reading, int fineness) {
  const vision::CloserLookParameters& p = look.options.closer_look;
  const cv::Point2f centre = vision::label_centre(label);
  const std::optional<double> seen_at =
      vision::plane_depth_at(look.plane, look.calibration, Eigen::Vector2d(centre.x, centre.y));
  if (!seen_at) return true;
  const double depth = *seen_at;
  const std::optional<double> distance = vision::closer_look_distance(plain_reading, depth, p, fineness);
  if (!distance) return true;
  CloserReading first;
  double from = *distance;
  LookOutcome outcome = first_look(look, label, centre, depth, from, fmt::format("closer{:02d}", i), first);
  if (outcome == LookOutcome::arm_lost) return false;
  if (outcome != LookOutcome::read) {
    ++look.stats.closer_looks_missed;
    return true;
  }
  ++look.stats.closer_looks;
  std::vector<vision::LabelReading> views = {plain_reading, first.plain};
  std::vector<double> scales = {1.0 / depth, 1.0 / from};
  if (first.plain.as_read() != plain_reading.as_read()) {
    const double nearer = from - p.tie_step;
    const double second_from = nearer >= p.min_distance ? nearer : from + p.tie_step;
    CloserReading second;
    outcome = look_from(look, label, centre, depth, second_from, fmt::format("closer{:02d}b", i), second);
    if (outcome == LookOutcome::arm_lost) return false;
    if (outcome == LookOutcome::read) {
      ++look.stats.closer_tie_looks;
      views.push_back(std::move(second.plain));
      scales.push_back(1.0 / second_from);
    }
  }
  vision::LabelReading plain = views[vision::median_reading(views, 1, scales)];
  spdlog::debug(
      "closer look at ({:.0f}, {:.0f}) from {:.3f} m (text {:.1f} px in the image read): read '{}' for '{}' (text "
      "{:.1f} px; second view '{}'), catalog '{}' for '{}'",
      centre.x, centre.y, from, plain_reading.text_height, first.plain.as_read(), plain_reading.as_read(),
      first.plain.text_height, views.size() > 2 ? views[2].as_read() : "-",
      first.with_catalog.catalog_entry.value_or("-"), reading.catalog_entry.value_or("-"));
  if (first.with_catalog.catalog_entry || !reading.catalog_entry) reading = std::move(first.with_catalog);
  if (plain.call_number || !plain_reading.call_number) plain_reading = std::move(plain);
  return true;
}

// the labels of the aligned view whose text is too small, read again from closer
// (vision::closer_look_distance) without the catalog until two readings agree
// (vision::closer_view_reader_parameters). The arm comes back to the aligned view after;
// false (with a note) when it did not.
bool closer_looks(hal::Robot& robot, const kinematics::ArmModel& arm, const StereoPair& aligned, int fineness,
                  const Readers& readers, const ShelfReadingOptions& options, ReadingStats& stats,
                  ShelfReadingObserver& observer, ShelfReading& reading) {
  const hal::StereoCalibration calibration = robot.camera->calibration();
  vision::PlaneParameters plane_parameters;
  plane_parameters.seed = options.plane_seed;
  const vision::PlaneEstimate plane =
      vision::estimate_label_plane(aligned.left, aligned.right, calibration, plane_parameters);
  if (!plane.valid) {
    stats.notes.push_back("no plane in the aligned view: no closer looks");
    return true;
  }
  const Eigen::VectorXd aligned_q = robot.arm->joint_state().position;
  LookContext look{robot,   arm,   calibration, plane,     readers,
                   options, stats, observer,    aligned_q, arm.forward(aligned_q, calibration.end_effector_frame)};
  for (std::size_t i = 0; i < reading.labels.size(); ++i) {
    if (!read_closer(look, i, reading.labels[i], reading.with_catalog[i], reading.as_read[i], fineness)) return false;
  }
  return !look.moved || back_to_aligned(look);
}

}  // namespace

std::optional<RobotReadings> align_to_books(hal::Robot& robot, const kinematics::ArmModel& arm,
                                            const ShelfReadingOptions& options, ReadingStats& stats,
                                            ShelfReadingObserver& observer) {
  const hal::StereoCalibration calibration = robot.camera->calibration();
  const StereoPair arrival = capture_pair(robot);
  observer.on_view("arrival", arrival.left.clone());
  vision::PlaneParameters plane_parameters;
  plane_parameters.seed = options.plane_seed;
  const vision::PlaneEstimate plane =
      vision::estimate_label_plane(arrival.left, arrival.right, calibration, plane_parameters);
  if (!plane.valid) {
    stats.notes.push_back("no plane estimate (" + std::to_string(plane.correspondences) + " matches, " +
                          std::to_string(plane.inliers) + " on the plane)");
    return std::nullopt;
  }
  observer.on_arrival(readings_of(robot), plane);
  const Eigen::Isometry3d base_T_ee = arm.forward(robot.arm->joint_state().position, calibration.end_effector_frame);
  const Eigen::Isometry3d motion =
      vision::alignment_motion(plane, calibration, options.working_distance, options.view_tilt);
  const MoveResult move = move_frame_to(robot, arm, base_T_ee * motion, calibration.end_effector_frame);
  if (!move.ok) {
    stats.notes.push_back("alignment: " + move.why);
    return std::nullopt;
  }
  const RobotReadings aligned = readings_of(robot);
  observer.on_aligned(aligned);
  return aligned;
}

ShelfReading read_shelf_view(hal::Robot& robot, const kinematics::ArmModel& arm, const Catalog& catalog,
                             vision::OcrEngine& engine, const ShelfReadingOptions& options, ReadingStats& stats,
                             ShelfReadingObserver& observer) {
  const StereoPair aligned = capture_pair(robot);
  // the labels are found in the video frame and read in a still taken where it was
  const cv::Mat still = capture_still(robot, options.reading_readout, aligned);
  const int fineness = still.cols / aligned.left.cols;
  observer.on_view("aligned", aligned.left.clone());
  if (fineness > 1) observer.on_view("aligned_still", still.clone());
  ShelfReading reading;
  reading.labels = vision::segment_labels(aligned.left);
  // "as read" is the OCR alone, as a reader without the catalog has it; "with catalog" is how
  // the robot reads (its retries stop once the catalog takes an entry clearly), each label alone
  const vision::LabelReader plain_reader(engine);
  // a closer view's reading without the catalog stops at two readings that agree, not at a
  // sure one (vision::closer_view_reader_parameters)
  const vision::LabelReader closer_plain_reader(engine, vision::closer_view_reader_parameters());
  vision::LabelReader reader(engine);
  reader.set_catalog(&catalog.index());
  reading.with_catalog.resize(reading.labels.size());
  reading.as_read.resize(reading.labels.size());
  for (std::size_t i = 0; i < reading.labels.size(); ++i) {
    read_label({reader, plain_reader}, still, vision::finer_quad(reading.labels[i], fineness), stats,
               reading.with_catalog[i], reading.as_read[i]);
  }
  reading.arm_back = !options.closer_looks || closer_looks(robot, arm, aligned, fineness, {reader, closer_plain_reader},
                                                           options, stats, observer, reading);
  std::vector<std::optional<std::string>> entries;
  for (const vision::LabelReading& r : reading.with_catalog) entries.push_back(r.catalog_entry);
  reading.by_shelf_order = entries_by_shelf_order(reading.labels, entries, catalog.in_shelf_order());
  return reading;
}

SweepResult sweep_shelf(hal::Robot& robot, vision::VisionPipeline& pipeline, const SweepOptions& options,
                        ReadingStats& stats, ShelfReadingObserver& observer) {
  if (!(options.seconds > 0.0) || !(options.speed > 0.0) ||
      !(options.frame_rate > 0.0 && options.frame_rate <= 100.0)) {
    throw InputError("sweep: the length and speed must be positive and the frame rate in (0, 100] frames/s");
  }
  // the direction along the shelf in the base's frame, on the floor
  const Eigen::Vector3d right = world_T_base(robot.base->odometry().pose).inverse().linear() * options.along;
  const Eigen::Vector2d direction = Eigen::Vector2d(right.x(), right.y()).normalized();
  const hal::Twist2d twist{options.speed * direction.x(), options.speed * direction.y(), 0.0};
  const double frame_period = 1.0 / options.frame_rate;
  double next_frame = 0.0;
  const Eigen::VectorXd hold = Eigen::VectorXd::Zero(robot.arm->dof());
  SweepResult result;
  std::string failure;
  const controllers::LoopResult sweep = controllers::run_arm_velocity_loop(
      robot,
      [&](const hal::JointState&, double elapsed) -> std::optional<Eigen::VectorXd> {
        if (elapsed >= options.seconds) return std::nullopt;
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
        if (robot.camera->retrieve(hal::CameraSide::left, left) != hal::ReturnStatus::ok || left.empty()) {
          failure = "the camera grabbed but gave no image";
          return std::nullopt;
        }
        observer.on_view(fmt::format("sweep{:05d}", result.frames), left.clone());
        const std::vector<vision::TrackedLabel>& tracked = pipeline.process(left);
        result.segmentation_tracking_milliseconds +=
            pipeline.last_timings().segmentation + pipeline.last_timings().tracking;
        ++result.frames;
        observer.on_sweep_frame(result.frames, readings_of(robot), tracked);
        return hold;
      },
      0.002, options.seconds + 5.0);
  // the base stops now, not at some later write
  robot.base->set_twist_command({});
  robot.write_all(robot.clock->now(), hal::Duration(0.002));
  if (!failure.empty() || !sweep.ok())
    stats.notes.push_back("sweep stopped: " + (failure.empty() ? sweep.detail : failure));
  return result;
}

}  // namespace librarian::tasks
