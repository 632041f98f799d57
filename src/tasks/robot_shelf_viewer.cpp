#include "librarian/tasks/robot_shelf_viewer.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "librarian/common/error.h"
#include "librarian/controllers/joint_motion.h"
#include "librarian/kinematics/librarian_arm.h"
#include "librarian/lcc/call_number.h"
#include "librarian/search/occupancy_grid.h"
#include "librarian/vision/plane_estimation.h"

namespace librarian::tasks {

namespace {
constexpr double kSamePosture = 0.02;  // rad on every joint: no posture change
}  // namespace

Eigen::VectorXd RobotShelfViewerOptions::default_travel_posture() {
  Eigen::VectorXd q(7);
  // S2 back, E1 folded, W1 bent: the tool and the camera within 0.3 m of the base's centre,
  // inside the disc the planner keeps clear
  q << 0.0, -0.8, 0.0, 2.35, 0.0, 1.6, 0.0;
  return q;
}

ShelfReadingOptions RobotShelfViewerOptions::default_reading() {
  ShelfReadingOptions reading;
  reading.closer_look.min_distance = 0.22;
  return reading;
}

void check_robot_shelf_viewer_options(const RobotShelfViewerOptions& o) {
  check_reach_options(o.reach);
  const auto check = [](bool ok, const char* field, const char* range) {
    if (!ok) throw InputError(fmt::format("shelf viewer option '{}' out of range: must be in {}", field, range));
  };
  check(o.label_above_board >= 0.0 && o.label_above_board <= 0.3, "label_above_board", "[0, 0.3] m");
  check(o.label_width > 0.0 && o.label_width <= 0.1, "label_width", "(0, 0.1] m");
  check(o.sweep_step > 0.0 && o.sweep_step <= 1.0, "sweep_step", "(0, 1]");
  check(o.retreat >= 0.0 && o.retreat <= 1.0, "retreat", "[0, 1] m");
  check(o.min_label_height >= 0.0 && o.min_label_height <= 2.0, "min_label_height", "[0, 2] m");
  check(o.travel_posture.size() == 7 && o.travel_posture.allFinite(), "travel_posture", "7 finite joint angles");
}

RobotShelfViewer::RobotShelfViewer(hal::Robot& robot, const kinematics::ArmModel& arm,
                                   const library::LibraryDescription& library, const Catalog& catalog,
                                   vision::OcrEngine& engine, BaseMover& mover, const RobotShelfViewerOptions& options)
    : robot_(robot),
      arm_(arm),
      library_(library),
      catalog_(catalog),
      engine_(engine),
      mover_(mover),
      options_(options) {
  check_robot_shelf_viewer_options(options);
}

void RobotShelfViewer::note(std::string text) {
  spdlog::info("{}", text);
  costs_.notes.push_back(std::move(text));
}

bool labels_in_sight(const kinematics::ArmModel& arm, double label_height, const RobotShelfViewerOptions& options) {
  return label_height >= options.min_label_height &&
         plan_shelf_stand(arm, label_height, options.label_width, std::nullopt, options.reach).has_value();
}

bool RobotShelfViewer::can_view(const search::ShelfPlace& place) const {
  const double height = bookcase(place.bookcase).shelf_top(place.shelf) + options_.label_above_board;
  return height >= options_.min_label_height && stand_for(place).has_value();
}

std::optional<ShelfStand> RobotShelfViewer::stand_for(const search::ShelfPlace& place) const {
  // planned once a label height: the IK behind it is seeded, the same each time
  const double height = bookcase(place.bookcase).shelf_top(place.shelf) + options_.label_above_board;
  const auto [it, fresh] = stands_.try_emplace(std::lround(height * 1000.0));
  if (fresh) it->second = plan_shelf_stand(arm_, height, options_.label_width, std::nullopt, options_.reach);
  return it->second;
}

bool RobotShelfViewer::read_from_above(const search::ShelfPlace& place) const {
  const std::optional<ShelfStand> stand = stand_for(place);
  return stand && stand->view_tilt < 0.0;
}

double RobotShelfViewer::now() const { return robot_.clock->now().count(); }

const library::Bookcase& RobotShelfViewer::bookcase(const std::string& id) const {
  for (const auto& placed : library_.bookcases()) {
    if (placed.bookcase->id == id) return *placed.bookcase;
  }
  throw InputError(fmt::format("{}: no bookcase '{}'", library_.source, id));
}

double RobotShelfViewer::view_width() const {
  const hal::CameraIntrinsics& left = robot_.camera->calibration().left;
  return left.width / left.K(0, 0) * options_.reading.working_distance;
}

bool RobotShelfViewer::stand_before(const search::ShelfPlace& place, double position) {
  const library::Bookcase& b = bookcase(place.bookcase);
  const double label_height = b.shelf_top(place.shelf) + options_.label_above_board;
  const std::optional<ShelfStand> stand = stand_for(place);
  if (!stand) {
    note(fmt::format("{}: no stand reaches labels {:.2f} m above the floor", search::to_string(place), label_height));
    return false;
  }
  view_tilt_ = stand->view_tilt;
  // the label's centre in the base's frame at the stand's reading posture, and on the map
  const Eigen::Isometry3d camera = arm_.forward(stand->reading, kinematics::frames::kCamera);
  const Eigen::Vector3d seen = camera.translation() + options_.reach.reading_distance * camera.linear().col(2);
  const library::Point2 label = search::on_map(b, b.module_left(place.module) + position, 0.0);
  const double yaw = search::facing(b);
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  const hal::Pose2d goal{label.x - (cy * seen.x() - sy * seen.y()), label.y - (sy * seen.x() + cy * seen.y()), yaw};
  // the arm changes posture only with the base backed off from the books: a posture's nails
  // reach to within centimetres of the shelf's board, and the move between two postures
  // sweeps them through it; then the base comes in to the stand, the arm held
  if (!leave_bookcase(place)) return false;
  const Eigen::VectorXd now = robot_.arm->joint_state().position;
  // along one shelf the arm keeps its posture (the last view's, aligned): the base alone moves
  const long height_mm = std::lround(label_height * 1000.0);
  const bool same_shelf = posture_height_mm_ == height_mm;
  posture_height_mm_ = height_mm;
  if (!same_shelf && (now - stand->reading).cwiseAbs().maxCoeff() > kSamePosture) {
    // where the tool keeps `retreat` from the books all the way from one posture to the
    // other (the sweep between them can reach farther than either): straight back from here
    // first, then along to before the stand
    const double clear = sweep_reach(now, stand->reading) + options_.retreat;
    const hal::Pose2d here = mover_.map_pose(robot_);
    const double from_here = distance_to_front(b, here), from_goal = distance_to_front(b, goal);
    if (from_here < clear && !move_base(place, here, from_here - clear, here.yaw)) return false;
    if (!move_base(place, goal, std::min(0.0, from_goal - clear), yaw) || !move_arm(place, *stand)) return false;
  }
  return move_base(place, goal, 0.0, yaw);
}

bool RobotShelfViewer::leave_bookcase(const search::ShelfPlace& place) {
  const std::string last = last_bookcase_;
  last_bookcase_ = place.bookcase;
  if (last.empty() || last == place.bookcase) return true;
  return fold(place.bookcase);
}

bool RobotShelfViewer::fold(const std::string& next) {
  // the planner keeps the base's disc clear, not an arm held out: straight back from the last
  // bookcase until the tool is clear of it, then the arm folds
  const Eigen::VectorXd now = robot_.arm->joint_state().position;
  if (!last_bookcase_.empty() && last_bookcase_ != next) {
    const hal::Pose2d here = mover_.map_pose(robot_);
    const double clear = sweep_reach(now, options_.travel_posture) + options_.retreat;
    const double from_here = distance_to_front(bookcase(last_bookcase_), here);
    if (from_here < clear && !move_base({last_bookcase_, 0, 0}, here, from_here - clear, here.yaw)) return false;
  }
  const controllers::LoopResult folded = controllers::move_arm_to(robot_, options_.travel_posture);
  posture_height_mm_.reset();
  if (!folded.ok()) note(fmt::format("the arm did not fold to move on: {}", folded.detail));
  return folded.ok();
}

bool RobotShelfViewer::step_back_and_fold() {
  const bool ok = fold("");
  last_bookcase_.clear();
  return ok;
}

double RobotShelfViewer::sweep_reach(const Eigen::VectorXd& from, const Eigen::VectorXd& to) const {
  double reach = std::max(reach_of(from), reach_of(to));
  for (const Eigen::VectorXd& q : controllers::joint_move_path(from, to, robot_.arm->velocity_limits()))
    reach = std::max(reach, reach_of(q));
  return reach;
}

double RobotShelfViewer::reach_of(const Eigen::VectorXd& posture) const {
  // the tool's tip, forward of the base's centre: the tcp and the nails' length beyond it
  // (2.3 cm on the librarian's gripper), with a margin
  constexpr double kNails = 0.06;
  return arm_.forward(posture, kinematics::frames::kTcp).translation().x() + kNails;
}

double RobotShelfViewer::distance_to_front(const library::Bookcase& b, const hal::Pose2d& pose) const {
  // the bookcase's y axis points into it from its front edge (y = 0)
  return -search::in_bookcase(b, {pose.x, pose.y}).y;
}

bool RobotShelfViewer::move_base(const search::ShelfPlace& place, const hal::Pose2d& to, double forward, double yaw) {
  const hal::Pose2d goal{to.x + forward * std::cos(yaw), to.y + forward * std::sin(yaw), yaw};
  const BaseMoveResult moved = mover_.move_to(robot_, goal);
  ++costs_.base_moves;
  costs_.base_travel += moved.travelled;
  if (!moved.ok) note(fmt::format("{}: the base did not get to its stand: {}", search::to_string(place), moved.why));
  return moved.ok;
}

bool RobotShelfViewer::move_arm(const search::ShelfPlace& place, const ShelfStand& stand) {
  const controllers::LoopResult moved = controllers::move_arm_to(robot_, stand.reading);
  ++costs_.camera_moves;
  if (!moved.ok()) {
    note(fmt::format("{}: the arm did not get to the reading posture: {}", search::to_string(place), moved.detail));
  }
  return moved.ok();
}

double RobotShelfViewer::along_shelf(const search::ShelfPlace& place, const Eigen::Vector3d& map_point) const {
  const library::Bookcase& b = bookcase(place.bookcase);
  return search::in_bookcase(b, {map_point.x(), map_point.y()}).x - b.module_left(place.module);
}

std::vector<search::SeenLabel> RobotShelfViewer::read_here(const search::ShelfPlace& place, bool closer_looks) {
  ReadingStats stats;
  // the observer sees each image under the place's name: "A2_m0_s3_aligned", ...
  struct Named final : ShelfReadingObserver {
    ShelfReadingObserver* watcher = nullptr;
    std::string prefix;
    void on_view(const std::string& name, const cv::Mat& left) override {
      if (watcher) watcher->on_view(prefix + name, left);
    }
  } quiet;
  quiet.watcher = observer_;
  quiet.prefix = fmt::format("{}_m{}_s{}_{:03d}_", place.bookcase, place.module, place.shelf, costs_.views);
  ShelfReadingOptions reading_options = options_.reading;
  // a view from above keeps its distance: closer, the tool below the camera meets the board
  reading_options.closer_looks = closer_looks && view_tilt_ >= 0.0;
  reading_options.view_tilt = view_tilt_;
  const std::optional<RobotReadings> aligned = align_to_books(robot_, arm_, reading_options, stats, quiet);
  std::vector<search::SeenLabel> seen;
  if (!aligned) {
    note(fmt::format("{}: no books' plane in view{}", search::to_string(place),
                     stats.notes.empty() ? "" : ": " + stats.notes.back()));
    return seen;
  }
  const ShelfReading reading = read_shelf_view(robot_, arm_, catalog_, engine_, reading_options, stats, quiet);
  ++costs_.views;
  costs_.ocr_calls += stats.ocr_labels + stats.plain_ocr_labels;
  costs_.ocr_milliseconds += stats.ocr_milliseconds + stats.plain_ocr_milliseconds;
  // where each label stands: its centre's ray to the books' plane as the aligned view faces
  // it, on the map
  const hal::StereoCalibration& calibration = robot_.camera->calibration();
  RobotReadings on_map = *aligned;
  on_map.odometry.pose = mover_.to_map(aligned->odometry.pose);
  const Eigen::Isometry3d map_T_left =
      world_T_frame(on_map, arm_, calibration.end_effector_frame, calibration.ee_T_left);
  const Eigen::Matrix3d K_inverse = calibration.left.K.inverse();
  for (std::size_t i = 0; i < reading.labels.size(); ++i) {
    cv::Point2f centre(0, 0);
    for (const cv::Point2f& corner : reading.labels[i].corners) centre += 0.25f * corner;
    const Eigen::Vector3d ray = K_inverse * Eigen::Vector3d(centre.x, centre.y, 1.0);
    const double depth = vision::aligned_depth(ray, options_.reading.working_distance, view_tilt_)
                             .value_or(options_.reading.working_distance);
    const Eigen::Vector3d point = map_T_left * (ray * (depth / ray.z()));
    const vision::LabelReading& r = reading.with_catalog[i];
    const std::string& text = r.catalog_entry ? *r.catalog_entry : r.call_number ? *r.call_number : std::string();
    seen.push_back({text, text.empty() ? 0.0 : r.confidence, along_shelf(place, point)});
  }
  std::sort(seen.begin(), seen.end(), [](const auto& a, const auto& b) { return a.position < b.position; });
  spdlog::debug("{}: {} labels read", search::to_string(place), seen.size());
  return seen;
}

std::vector<search::SeenLabel> RobotShelfViewer::view(const search::ShelfPlace& place, double from) {
  if (!stand_before(place, from + view_width() / 2.0)) return {};
  return read_here(place, false);
}

void RobotShelfViewer::sweep(const search::ShelfPlace& place, double from, double to,
                             const std::function<bool(const search::SeenLabel&)>& on_label) {
  const double width = view_width(), step = options_.sweep_step * width;
  double reported = -1e9;  // the position of the last label given: the views overlap
  for (double left = from; left < to; left += step) {
    if (!stand_before(place, left + width / 2.0)) return;
    for (const search::SeenLabel& label : read_here(place, false)) {
      if (label.position < from || label.position > to || label.position < reported + options_.label_width / 2.0) {
        continue;
      }
      reported = label.position;
      if (!on_label(label)) return;
    }
  }
}

search::SeenLabel RobotShelfViewer::look_closer(const search::ShelfPlace& place, const search::SeenLabel& label) {
  // the label centred in a view of its own, read at the camera's full read-out with closer looks
  if (!stand_before(place, label.position)) return label;
  const std::vector<search::SeenLabel> seen = read_here(place, true);
  const auto nearest = std::min_element(seen.begin(), seen.end(), [&](const auto& a, const auto& b) {
    return std::abs(a.position - label.position) < std::abs(b.position - label.position);
  });
  if (nearest == seen.end() || std::abs(nearest->position - label.position) > options_.label_width) return label;
  return *nearest;
}

}  // namespace librarian::tasks
