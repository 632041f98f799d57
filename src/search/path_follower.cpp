#include "librarian/search/path_follower.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "librarian/common/error.h"

namespace librarian::search {

void check_follower_options(const FollowerOptions& o) {
  const auto check = [](double value, double low, double high, bool open_low, const char* field) {
    if (!(value <= high && (open_low ? value > low : value >= low))) {
      throw InputError(fmt::format("follower option '{}' {} out of range: must be in {}{}, {}]", field, value,
                                   open_low ? "(" : "[", low, high));
    }
  };
  check(o.max_speed, 0.0, 2.0, true, "max_speed");
  check(o.max_acceleration, 0.0, 5.0, true, "max_acceleration");
  check(o.max_turn_rate, 0.0, 3.0, true, "max_turn_rate");
  check(o.look_ahead, 0.05, 3.0, false, "look_ahead");
  check(o.position_gain, 0.0, 10.0, true, "position_gain");
  check(o.heading_gain, 0.0, 10.0, true, "heading_gain");
  check(o.position_tolerance, 0.0, 0.5, true, "position_tolerance");
  check(o.heading_tolerance, 0.0, 0.5, true, "heading_tolerance");
  check(o.face_travel_beyond, 0.0, 100.0, false, "face_travel_beyond");
}

namespace {

struct Projection {
  library::Point2 point;
  double distance = 0.0;  // from the query
  double t = 0.0;         // along the segment, [0, 1]
};

Projection project(library::Point2 p, library::Point2 a, library::Point2 b) {
  const double dx = b.x - a.x, dy = b.y - a.y, length2 = dx * dx + dy * dy;
  const double t = length2 > 0 ? std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / length2, 0.0, 1.0) : 1.0;
  const library::Point2 q{a.x + t * dx, a.y + t * dy};
  return {q, std::hypot(p.x - q.x, p.y - q.y), t};
}

double distance(library::Point2 a, library::Point2 b) { return std::hypot(b.x - a.x, b.y - a.y); }

}  // namespace

PathFollower::PathFollower(Path path, double goal_yaw, const FollowerOptions& options)
    : path_(std::move(path)), goal_yaw_(goal_yaw), options_(options) {
  check_follower_options(options);
  if (path_.waypoints.empty()) throw InputError("a path to follow needs at least one waypoint");
  if (path_.waypoints.size() == 1) path_.waypoints.push_back(path_.waypoints.front());
}

library::Point2 PathFollower::carrot(const hal::Pose2d& pose) const {
  // from the nearest point of the current segment, look_ahead on along the path
  const auto& w = path_.waypoints;
  const Projection on = project({pose.x, pose.y}, w[segment_], w[segment_ + 1]);
  double left = options_.look_ahead;
  library::Point2 from = on.point;
  for (std::size_t i = segment_ + 1; i < w.size(); ++i) {
    const double d = distance(from, w[i]);
    if (d >= left) return {from.x + (w[i].x - from.x) * left / d, from.y + (w[i].y - from.y) * left / d};
    left -= d;
    from = w[i];
  }
  return w.back();
}

double PathFollower::remaining(const hal::Pose2d& pose) const {
  const auto& w = path_.waypoints;
  const Projection on = project({pose.x, pose.y}, w[segment_], w[segment_ + 1]);
  double total = on.distance + distance(on.point, w[segment_ + 1]);
  for (std::size_t i = segment_ + 2; i < w.size(); ++i) total += distance(w[i - 1], w[i]);
  return total;
}

hal::Twist2d PathFollower::to_base(const hal::Pose2d& pose, double wz) const {
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  return {c * vx_ + s * vy_, -s * vx_ + c * vy_, wz};
}

hal::Twist2d PathFollower::command(const hal::Pose2d& pose, double period) {
  const auto& w = path_.waypoints;
  // move on to the next segment once it is nearer
  while (segment_ + 2 < w.size() && project({pose.x, pose.y}, w[segment_ + 1], w[segment_ + 2]).distance <=
                                        project({pose.x, pose.y}, w[segment_], w[segment_ + 1]).distance) {
    ++segment_;
  }
  const double to_goal = distance({pose.x, pose.y}, w.back());
  const double heading_error = std::remainder(goal_yaw_ - pose.yaw, 2.0 * M_PI);
  if (to_goal < options_.position_tolerance && std::abs(heading_error) < options_.heading_tolerance) {
    arrived_ = true;
    vx_ = vy_ = 0.0;
    return {};
  }
  arrived_ = false;
  const library::Point2 target = carrot(pose);
  const double dx = target.x - pose.x, dy = target.y - pose.y, d = std::hypot(dx, dy);
  const double left = remaining(pose);
  const double speed =
      std::min({options_.max_speed, std::sqrt(2.0 * options_.max_acceleration * left), options_.position_gain * left});
  const double wanted_x = d > 1e-9 ? dx / d * speed : 0.0, wanted_y = d > 1e-9 ? dy / d * speed : 0.0;
  // the change of velocity within the acceleration limit
  const double ax = wanted_x - vx_, ay = wanted_y - vy_, change = std::hypot(ax, ay);
  const double allowed = options_.max_acceleration * period;
  const double scale = change > allowed ? allowed / change : 1.0;
  vx_ += ax * scale;
  vy_ += ay * scale;
  // far from the goal the base faces the way it drives, near it the goal's heading
  const double facing = options_.face_travel_beyond > 0.0 && left > options_.face_travel_beyond && d > 1e-9
                            ? std::remainder(std::atan2(dy, dx) - pose.yaw, 2.0 * M_PI)
                            : heading_error;
  const double wz = std::clamp(options_.heading_gain * facing, -options_.max_turn_rate, options_.max_turn_rate);
  return to_base(pose, wz);
}

hal::Twist2d PathFollower::brake(const hal::Pose2d& pose, double period) {
  const double speed = std::hypot(vx_, vy_), allowed = options_.max_acceleration * period;
  const double scale = speed > allowed ? (speed - allowed) / speed : 0.0;
  vx_ *= scale;
  vy_ *= scale;
  return to_base(pose, 0.0);
}

}  // namespace librarian::search
