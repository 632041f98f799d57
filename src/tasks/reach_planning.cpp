#include "librarian/tasks/reach_planning.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "librarian/common/error.h"
#include "librarian/kinematics/inverse_kinematics.h"
#include "librarian/kinematics/librarian_arm.h"
#include "librarian/tasks/grasp_task.h"

namespace librarian::tasks {
namespace {

constexpr double kStandWidth = 0.01;  // m, the opening a stand is planned with (the set-up's)
constexpr double kPathStep = 0.04;    // m, the longest step along the grasp's path checked
constexpr double kPathTurn = 0.1;     // rad, the largest turn of the levelling checked at once

void require(bool ok, const std::string& field, const std::string& range) {
  if (!ok) throw InputError("reach options: " + field + " must be " + range);
}

// the path past the approach's start, as the grasp goes: in, still pitched, while the servo
// sees the label; levelled about the long nail's tip once it no longer does (level_gap from
// the spines); in to the spines, to the insertion's depth, and out with the book. Followed
// in steps of at most kPathStep, each solved from the last with no restart, so a path the
// arm can only take by jumping to another posture does not count
bool follows_level_path(const kinematics::ArmModel& arm, const Eigen::Matrix3d& task_axes, const Eigen::Vector3d& edge,
                        double width, const Eigen::VectorXd& start, const ReachOptions& options,
                        const controllers::ApproachGeometry& geometry) {
  const double level_gap = std::min(options.level_gap, geometry.start_gap);
  // (pitch, gap) at each way point
  const std::vector<std::pair<double, double>> way = {
      {geometry.pitch, geometry.start_gap}, {geometry.pitch, level_gap}, {0.0, level_gap}, {0.0, 0.0},
      {0.0, -options.insertion_depth},      {0.0, options.pull_out}};
  kinematics::IkOptions ik;
  ik.posture_gain = 0.5;
  ik.restarts = 0;
  Eigen::VectorXd q = start;
  controllers::ApproachGeometry g = geometry;
  for (std::size_t w = 1; w < way.size(); ++w) {
    const auto [pitch0, gap0] = way[w - 1];
    const auto [pitch1, gap1] = way[w];
    const int steps = std::max(1, static_cast<int>(std::ceil(std::max(std::abs(gap1 - gap0) / kPathStep,
                                                                      std::abs(pitch1 - pitch0) / kPathTurn))));
    for (int k = 1; k <= steps; ++k) {
      const double f = static_cast<double>(k) / steps;
      g.pitch = pitch0 + f * (pitch1 - pitch0);
      g.start_gap = gap0 + f * (gap1 - gap0);
      ik.posture = q;
      const kinematics::IkResult r = kinematics::solve_ik(arm, controllers::approach_pose(task_axes, edge, width, g),
                                                          kinematics::frames::kTcp, q, ik);
      if (!r.converged) return false;
      q = r.q;
    }
  }
  return true;
}

// whether the label's edge `edge` stays within the options' angle of the left camera's axis
// vertically (up or down; sideways it is the servo's own error), from the approach's start
// over the servo's travel: the camera is rigid on the tool, so the tool's pose alone says
// where the label is seen
bool label_in_view(const kinematics::ArmModel& arm, const Eigen::VectorXd& q, const Eigen::Matrix3d& task_axes,
                   const Eigen::Vector3d& edge, double width, const ReachOptions& options,
                   controllers::ApproachGeometry geometry) {
  const Eigen::Isometry3d tcp_T_left =
      arm.forward(q, kinematics::frames::kTcp).inverse() * arm.forward(q, kinematics::frames::kLeftOptical);
  for (const double gap : {geometry.start_gap, std::max(geometry.start_gap - options.servo_travel, 0.0)}) {
    geometry.start_gap = gap;
    const Eigen::Vector3d seen =
        (controllers::approach_pose(task_axes, edge, width, geometry) * tcp_T_left).inverse() * edge;
    if (!(seen.z() > 0.0) || std::abs(std::atan2(seen.y(), seen.z())) > options.max_label_angle) return false;
  }
  return true;
}

// whether the nails at the options' tip height `index` stay under the top of a book
// `book_height` tall; of a book of unknown height, only the first is tried
bool tip_fits(std::size_t index, std::optional<double> book_height, const ReachOptions& options,
              const controllers::ApproachGeometry& geometry) {
  if (!book_height) return index == 0;
  return options.tip_heights[index] + geometry.gripper.nail_half_height <=
         *book_height - options.label_above_bottom - options.top_clearance;
}

// the first start gap, tip height and pitch whose start (reached with `start_restarts`, the
// label in view) and path the arm reaches
std::optional<ApproachReach> first_reached_approach(const kinematics::ArmModel& arm, const Eigen::Matrix3d& task_axes,
                                                    const Eigen::Vector3d& edge, double width,
                                                    const Eigen::VectorXd& q_now, std::optional<double> book_height,
                                                    const ReachOptions& options,
                                                    const controllers::ApproachGeometry& geometry, int start_restarts) {
  kinematics::IkOptions start_ik;
  start_ik.posture = q_now;
  start_ik.posture_gain = 0.5;
  start_ik.restarts = start_restarts;
  for (const double gap : options.start_gaps) {
    for (std::size_t t = 0; t < options.tip_heights.size(); ++t) {
      if (!tip_fits(t, book_height, options, geometry)) continue;
      for (const double pitch : options.approach_pitches) {
        controllers::ApproachGeometry g = geometry;
        g.pitch = pitch;
        g.tip_above_label = options.tip_heights[t];
        g.start_gap = gap;
        const kinematics::IkResult start = kinematics::solve_ik(
            arm, controllers::approach_pose(task_axes, edge, width, g), kinematics::frames::kTcp, q_now, start_ik);
        if (!start.converged || !label_in_view(arm, start.q, task_axes, edge, width, options, g)) continue;
        if (follows_level_path(arm, task_axes, edge, width, start.q, options, g)) {
          return ApproachReach{pitch, g.tip_above_label, gap, start.q};
        }
      }
    }
  }
  return std::nullopt;
}

// the books' task frame of a base at the origin facing +x: x to the right, y down
Eigen::Matrix3d canonical_task_axes() {
  Eigen::Matrix3d axes;
  axes.col(0) = -Eigen::Vector3d::UnitY();
  axes.col(1) = -Eigen::Vector3d::UnitZ();
  axes.col(2) = Eigen::Vector3d::UnitX();
  return axes;
}

// one way to read and approach: the view's tilt, the approach's tip height, pitch and start
struct StandKind {
  double tilt = 0.0;
  double tip = 0.0;
  double pitch = 0.0;
  double gap = 0.0;
};

// whether an approach's start is reached at all (from the grasp posture, with restarts) with
// the label in view, by start gap, tip height, pitch and standoff (um and urad): the view's
// tilt does not change it, so every tilt's trial shares it and skips the stands it rules out
using StartKey = std::array<long, 4>;
using StartsReached = std::map<StartKey, bool>;

// stands of the canonical base for one kind: reading view and approach, memoised by standoff
class StandTrial {
 public:
  StandTrial(const kinematics::ArmModel& arm, double label_height, double label_width,
             std::optional<double> book_height, const ReachOptions& options, const StandKind& kind,
             StartsReached& starts)
      : arm_(arm),
        label_height_(label_height),
        label_width_(label_width),
        book_height_(book_height),
        options_(options),
        kind_(kind),
        starts_(starts) {}

  // whether the stand `standoff` reaches both the view and the approach
  bool reaches(double standoff, Eigen::VectorXd* reading = nullptr) {
    const long key = std::lround(standoff * 1e6);  // um: stands off the grid (the margin's) keep their own
    auto [it, fresh] = tried_.try_emplace(key);
    if (fresh) it->second = try_stand(standoff);
    if (reading && it->second) *reading = *it->second;
    return it->second.has_value();
  }

 private:
  std::optional<Eigen::VectorXd> try_stand(double standoff) const {
    const Eigen::Matrix3d axes = canonical_task_axes();
    // the base's front, at the start, no nearer the spines than its clearance
    if (standoff + kind_.gap - options_.mount_forward - options_.base_radius < options_.base_clearance - 1e-9) {
      return std::nullopt;
    }
    controllers::ApproachGeometry geometry;
    geometry.pitch = kind_.pitch;
    geometry.tip_above_label = kind_.tip;
    geometry.start_gap = kind_.gap;
    // the label's edge placed so that the approach's tcp is `standoff` ahead of the mount
    const Eigen::Vector3d tcp_from_edge =
        controllers::approach_pose(axes, Eigen::Vector3d::Zero(), kStandWidth, geometry).translation();
    const Eigen::Vector3d edge(options_.mount_forward + standoff - tcp_from_edge.x(), -tcp_from_edge.y(),
                               label_height_);
    if (!start_reached(standoff, axes, edge, geometry)) return std::nullopt;
    const Eigen::Isometry3d camera =
        reading_camera_pose(axes, edge + 0.5 * label_width_ * axes.col(0), kind_.tilt, options_.reading_distance);
    kinematics::IkOptions view;
    view.posture = grasp_posture();
    view.posture_gain = 0.5;
    view.restarts = options_.check_restarts;
    const kinematics::IkResult seen =
        kinematics::solve_ik(arm_, camera, kinematics::frames::kCamera, grasp_posture(), view);
    if (!seen.converged) return std::nullopt;
    ReachOptions one = options_;
    one.approach_pitches = {kind_.pitch};
    one.tip_heights = {kind_.tip};
    one.start_gaps = {kind_.gap};
    if (!first_reached_approach(arm_, axes, edge, kStandWidth, seen.q, book_height_, one, geometry,
                                options_.check_restarts)) {
      return std::nullopt;
    }
    return seen.q;
  }

  bool start_reached(double standoff, const Eigen::Matrix3d& axes, const Eigen::Vector3d& edge,
                     const controllers::ApproachGeometry& geometry) const {
    const StartKey key{std::lround(kind_.gap * 1e6), std::lround(kind_.tip * 1e6), std::lround(kind_.pitch * 1e6),
                       std::lround(standoff * 1e6)};
    auto [it, fresh] = starts_.try_emplace(key, false);
    if (!fresh) return it->second;
    kinematics::IkOptions ik;
    ik.posture = grasp_posture();
    ik.posture_gain = 0.5;
    ik.restarts = options_.check_restarts;
    const kinematics::IkResult start =
        kinematics::solve_ik(arm_, controllers::approach_pose(axes, edge, kStandWidth, geometry),
                             kinematics::frames::kTcp, grasp_posture(), ik);
    it->second = start.converged && label_in_view(arm_, start.q, axes, edge, kStandWidth, options_, geometry);
    return it->second;
  }

  const kinematics::ArmModel& arm_;
  double label_height_;
  double label_width_;
  std::optional<double> book_height_;
  const ReachOptions& options_;
  StandKind kind_;
  StartsReached& starts_;
  std::map<long, std::optional<Eigen::VectorXd>> tried_;
};

// `values` with `first` moved to the front (added when it is not among them)
std::vector<double> first_of(std::vector<double> values, double first) {
  std::erase_if(values, [&](double v) { return std::abs(v - first) < 1e-9; });
  values.insert(values.begin(), first);
  return values;
}

// the standoffs tried, nearest the preferred one first
std::vector<double> standoffs_by_preference(const ReachOptions& o) {
  std::vector<double> s{o.standoff};
  const int n = static_cast<int>(std::floor((o.max_standoff - o.min_standoff) / o.standoff_step + 1e-9));
  for (int i = 0; i <= n; ++i) {
    const double x = o.min_standoff + i * o.standoff_step;
    if (std::abs(x - o.standoff) > 1e-9) s.push_back(x);
  }
  std::stable_sort(s.begin(), s.end(),
                   [&](double a, double b) { return std::abs(a - o.standoff) < std::abs(b - o.standoff); });
  return s;
}

// the preferred standoff of one kind that reaches, with the margin when `margin`
std::optional<ShelfStand> best_stand(StandTrial& trial, const StandKind& kind, bool margin, const ReachOptions& o) {
  for (const double s : standoffs_by_preference(o)) {
    ShelfStand stand{kind.tilt, kind.pitch, kind.tip, kind.gap, s, margin, {}};
    if (!trial.reaches(s, &stand.reading)) continue;
    if (margin && !(trial.reaches(s - o.margin) && trial.reaches(s + o.margin))) continue;
    return stand;
  }
  return std::nullopt;
}

}  // namespace

void check_reach_options(const ReachOptions& o) {
  require(!o.view_tilts.empty() && !o.approach_pitches.empty(), "view_tilts and approach_pitches",
          "lists of at least one angle");
  for (const double t : o.view_tilts)
    require(std::abs(t) <= units::kPi / 3.0 + 1e-9, "view_tilts", "within [-pi/3, pi/3] rad");
  for (const double p : o.approach_pitches) {
    require(p > 0.0 && p <= units::kPi / 3.0 + 1e-9, "approach_pitches", "within (0, pi/3] rad");
  }
  require(o.min_standoff > 0.0 && o.max_standoff > o.min_standoff, "min_standoff and max_standoff",
          "positive, max above min (m)");
  require(o.standoff >= o.min_standoff && o.standoff <= o.max_standoff, "standoff",
          "within [min_standoff, max_standoff] (m)");
  require(o.standoff_step > 0.0 && o.standoff_step <= 0.1, "standoff_step", "within (0, 0.1] m");
  require(o.margin >= 0.0 && o.margin <= 0.2, "margin", "within [0, 0.2] m");
  require(o.reading_distance > 0.0, "reading_distance", "positive (m)");
  require(o.insertion_depth >= 0.0 && o.pull_out >= 0.0, "insertion_depth and pull_out", "non-negative (m)");
  require(o.check_restarts >= 0 && o.check_restarts <= 50, "check_restarts", "within [0, 50]");
  require(!o.tip_heights.empty(), "tip_heights", "a list of at least one height");
  for (const double t : o.tip_heights) require(t >= -0.05 && t <= 0.3, "tip_heights", "within [-0.05, 0.3] m");
  require(o.top_clearance >= 0.0 && o.label_above_bottom >= 0.0, "top_clearance and label_above_bottom",
          "non-negative (m)");
  require(o.servo_travel > 0.0 && o.level_gap >= 0.0, "servo_travel and level_gap", "positive and non-negative (m)");
  require(!o.start_gaps.empty(), "start_gaps", "a list of at least one gap");
  for (const double g : o.start_gaps) require(g >= 0.1 && g <= 0.5, "start_gaps", "within [0.1, 0.5] m");
  require(o.base_radius >= 0.0 && o.base_clearance >= 0.0, "base_radius and base_clearance", "non-negative (m)");
  require(std::isfinite(o.mount_forward) && std::abs(o.mount_forward) <= 1.0, "mount_forward", "within [-1, 1] m");
  require(o.max_label_angle > 0.0 && o.max_label_angle <= units::kPi / 4.0 + 1e-9, "max_label_angle",
          "within (0, pi/4] rad");
}

ReachOptions preferring(const ReachOptions& options, const ShelfStand& stand) {
  check_reach_options(options);
  ReachOptions o = options;
  o.start_gaps = first_of(o.start_gaps, stand.start_gap);
  o.tip_heights = first_of(o.tip_heights, stand.tip_above_label);
  o.approach_pitches = first_of(o.approach_pitches, stand.approach_pitch);
  check_reach_options(o);
  return o;
}

Eigen::Isometry3d reading_camera_pose(const Eigen::Matrix3d& task_axes, const Eigen::Vector3d& label_centre,
                                      double view_tilt, double reading_distance) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(view_tilt, task_axes.col(0)).toRotationMatrix() * task_axes;
  pose.translation() = label_centre - reading_distance * pose.linear().col(2);
  return pose;
}

std::optional<ApproachReach> plan_approach_reach(const kinematics::ArmModel& arm, const Eigen::Matrix3d& task_axes,
                                                 const Eigen::Vector3d& edge, double width,
                                                 const Eigen::VectorXd& q_now, std::optional<double> book_height,
                                                 const ReachOptions& options,
                                                 const controllers::ApproachGeometry& geometry) {
  check_reach_options(options);
  if (!edge.allFinite() || !(width > 0.0) || (book_height && !std::isfinite(*book_height))) {
    throw InputError("plan_approach_reach: the label's edge, the opening and the book's height must be finite");
  }
  return first_reached_approach(arm, task_axes, edge, width, q_now, book_height, options, geometry,
                                kinematics::IkOptions{}.restarts);
}

std::optional<ShelfStand> plan_shelf_stand(const kinematics::ArmModel& arm, double label_height, double label_width,
                                           std::optional<double> book_height, const ReachOptions& options) {
  check_reach_options(options);
  if (!std::isfinite(label_height) || !std::isfinite(label_width) || (book_height && !std::isfinite(*book_height))) {
    throw InputError("plan_shelf_stand: the label's height and width and the book's height must be finite");
  }
  const controllers::ApproachGeometry geometry;
  std::optional<ShelfStand> without_margin;
  StartsReached starts;
  for (const double gap : options.start_gaps) {
    for (std::size_t t = 0; t < options.tip_heights.size(); ++t) {
      if (!tip_fits(t, book_height, options, geometry)) continue;
      for (const double tilt : options.view_tilts) {
        for (const double pitch : options.approach_pitches) {
          const StandKind kind{tilt, options.tip_heights[t], pitch, gap};
          StandTrial trial(arm, label_height, label_width, book_height, options, kind, starts);
          if (std::optional<ShelfStand> s = best_stand(trial, kind, true, options)) return s;
          if (!without_margin) without_margin = best_stand(trial, kind, false, options);
        }
      }
    }
  }
  return without_margin;
}

}  // namespace librarian::tasks
