#include "librarian/search/navigator.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "librarian/common/error.h"

namespace librarian::search {

void check_navigation_options(const NavigationOptions& o) {
  check_planner_options(o.planner);
  check_follower_options(o.follower);
  check_localization_options(o.localization);
  const auto check = [](bool ok, const char* field, const char* range) {
    if (!ok) throw InputError(fmt::format("navigation option '{}' out of range: must be in {}", field, range));
  };
  check(o.stop_distance >= 0.1 && o.stop_distance <= 3.0, "stop_distance", "[0.1, 3] m");
  check(o.replan_after >= 0.0 && o.replan_after <= 60.0, "replan_after", "[0, 60] s");
  check(o.obstacle_radius >= 0.05 && o.obstacle_radius <= 1.0, "obstacle_radius", "[0.05, 1] m");
  check(o.safety_margin >= 0.0 && o.safety_margin <= 1.0, "safety_margin", "[0, 1] m");
  check(o.refine_within >= 0.0 && o.refine_within <= 10.0, "refine_within", "[0, 10] m");
  check(o.update_distance >= 0.0 && o.update_distance <= 1.0, "update_distance", "[0, 1] m");
  check(o.update_turn >= 0.0 && o.update_turn <= 1.0, "update_turn", "[0, 1] rad");
}

const char* to_string(NavigationState state) {
  switch (state) {
    case NavigationState::driving:
      return "driving";
    case NavigationState::blocked:
      return "blocked";
    case NavigationState::arrived:
      return "arrived";
    case NavigationState::no_path:
      return "no path";
  }
  return "no path";
}

Navigator::Navigator(const OccupancyGrid& map, const hal::Pose2d& start, const hal::Pose2d& odometry,
                     const NavigationOptions& options)
    : map_(map), options_(options), localization_(map, start, options.localization), last_odometry_(odometry) {
  check_navigation_options(options);
}

bool Navigator::go_to(const hal::Pose2d& goal) {
  goal_ = goal;
  const hal::Pose2d from = belief();
  std::optional<Path> path = plan_path(map_, {from.x, from.y}, {goal.x, goal.y}, options_.planner);
  if (!path) {
    follower_.reset();
    state_ = NavigationState::no_path;
    return false;
  }
  planned_length_ += path->length();
  follower_.emplace(std::move(*path), goal.yaw, options_.follower);
  state_ = NavigationState::driving;
  blocked_for_ = 0.0;
  return true;
}

NavigationStep Navigator::step(const hal::Pose2d& odometry, const hal::LaserScan* scan, double period) {
  // localization: the odometry's increment, then the scan once the base has moved enough
  const hal::Pose2d moved = odometry_increment(last_odometry_, odometry);
  last_odometry_ = odometry;
  localization_.predict(moved);
  moved_since_update_ = compose(moved_since_update_, moved);
  if (scan && (std::hypot(moved_since_update_.x, moved_since_update_.y) >= options_.update_distance ||
               std::abs(moved_since_update_.yaw) >= options_.update_turn)) {
    localization_.update(*scan);
    moved_since_update_ = {};
  }
  // near the goal, every scan matched to the map: the stand's precision
  if (scan && follower_ && follower_->remaining(belief()) < options_.refine_within) localization_.refine(*scan);
  NavigationStep out;
  out.belief = belief();
  if (!follower_ || state_ == NavigationState::no_path) {
    out.state = state_;
    return out;
  }
  // a stop for what the laser sees in the way (the last scan's verdict holds until the next),
  // and a way around it when it stays
  if (scan) {
    blockage_ = follower_->arrived() ? Blockage{} : blocked_by(*scan, out.belief);
    way_blocked_ = blockage_.any();
  }
  if (way_blocked_) {
    if (state_ != NavigationState::blocked) {
      spdlog::debug("navigation: blocked at ({:.2f}, {:.2f}) by something the map does not have", out.belief.x,
                    out.belief.y);
    }
    blocked_for_ += period;
    state_ = NavigationState::blocked;
    if (scan && blocked_for_ >= options_.replan_after && plan_around(*scan, out.belief)) {
      state_ = NavigationState::driving;
      way_blocked_ = false;
    }
    // only something at arm's length, nothing ahead: the base steps back from it, lest it and
    // someone waiting for it wait for ever
    out.command = follower_->brake(out.belief, period);
    if (!blockage_.corridor && blockage_.near) out.command = step_back_from(*blockage_.near, out.belief);
    out.state = state_;
    return out;
  }
  if (state_ == NavigationState::blocked) state_ = NavigationState::driving;
  blocked_for_ = 0.0;
  out.command = follower_->command(out.belief, period);
  state_ = follower_->arrived() ? NavigationState::arrived : NavigationState::driving;
  out.state = state_;
  return out;
}

Navigator::Blockage Navigator::blocked_by(const hal::LaserScan& scan, const hal::Pose2d& belief) const {
  // the corridor the base sweeps toward the point it drives to: as wide as the base, from its
  // centre to stop_distance beyond its edge (or to the goal, when that is nearer)
  const library::Point2 carrot = follower_->carrot(belief);
  const double dx = carrot.x - belief.x, dy = carrot.y - belief.y, d = std::hypot(dx, dy);
  Blockage blockage;
  // something the map does not have at arm's length, that the way would bring nearer: a
  // protective stop (the nearest such return)
  double nearest = options_.planner.robot_radius + options_.safety_margin;
  for (const library::Point2& p : unmapped_returns(scan, belief)) {
    const double px = p.x - belief.x, py = p.y - belief.y, r = std::hypot(px, py);
    if (r < nearest && (d < 1e-6 || px * dx + py * dy > 0.0)) {
      nearest = r;
      blockage.near = p;
    }
  }
  if (d < 1e-6) return blockage;
  const double along_x = dx / d, along_y = dy / d;
  const double radius = options_.planner.robot_radius;
  const double reach = radius + std::min(options_.stop_distance, follower_->remaining(belief));
  const hal::Pose2d sensor = compose(belief, options_.localization.scanner_mount);
  for (std::size_t i = 0; i < scan.ranges.size() && !blockage.corridor; ++i) {
    if (!scan.valid(i)) continue;
    const double bearing = sensor.yaw + scan.bearing(i);
    const double x = sensor.x + scan.ranges[i] * std::cos(bearing) - belief.x;
    const double y = sensor.y + scan.ranges[i] * std::sin(bearing) - belief.y;
    const double ahead = x * along_x + y * along_y, aside = -x * along_y + y * along_x;
    blockage.corridor = ahead > 0.0 && ahead < reach && std::abs(aside) < radius;
  }
  return blockage;
}

hal::Twist2d Navigator::step_back_from(const library::Point2& near, const hal::Pose2d& belief) const {
  constexpr double kSpeed = 0.1;  // m/s
  const double px = belief.x - near.x, py = belief.y - near.y, r = std::hypot(px, py);
  if (r < 1e-6) return {};
  // not into what the map has behind it (the laser does not see behind the base)
  const double to_x = belief.x + 0.1 * px / r, to_y = belief.y + 0.1 * py / r;
  if (map_.clearance(to_x, to_y) < options_.planner.robot_radius) return {};
  // the map frame's direction in the base's
  const double c = std::cos(belief.yaw), s = std::sin(belief.yaw);
  return {kSpeed * (c * px + s * py) / r, kSpeed * (-s * px + c * py) / r, 0.0};
}

std::vector<library::Point2> Navigator::unmapped_returns(const hal::LaserScan& scan, const hal::Pose2d& belief) const {
  const hal::Pose2d sensor = compose(belief, options_.localization.scanner_mount);
  std::vector<library::Point2> points;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    if (!scan.valid(i)) continue;
    const double bearing = sensor.yaw + scan.bearing(i);
    const library::Point2 p{sensor.x + scan.ranges[i] * std::cos(bearing),
                            sensor.y + scan.ranges[i] * std::sin(bearing)};
    // a return on (or next to) the map's own things is the map's
    if (map_.clearance(p.x, p.y) > 2.0 * map_.resolution()) points.push_back(p);
  }
  return points;
}

bool Navigator::plan_around(const hal::LaserScan& scan, const hal::Pose2d& belief) {
  // what stands so near that the base's own place would be closed is left out: a path must
  // start where the base is, and the stops still guard the way out
  std::vector<library::Point2> returns = unmapped_returns(scan, belief);
  const double near = options_.planner.robot_radius + options_.obstacle_radius - map_.resolution();
  returns.erase(
      std::remove_if(returns.begin(), returns.end(),
                     [&](const library::Point2& p) { return std::hypot(p.x - belief.x, p.y - belief.y) < near; }),
      returns.end());
  const OccupancyGrid seen = map_.with_obstacles(returns, options_.obstacle_radius);
  std::optional<Path> path = plan_path(seen, {belief.x, belief.y}, {goal_->x, goal_->y}, options_.planner);
  blocked_for_ = 0.0;
  spdlog::debug("navigation: {} around what blocks the way at ({:.2f}, {:.2f})", path ? "a path" : "no path", belief.x,
                belief.y);
  if (!path) return false;
  ++replans_;
  planned_length_ += path->length();
  follower_.emplace(std::move(*path), goal_->yaw, options_.follower);
  return true;
}

}  // namespace librarian::search
