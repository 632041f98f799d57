#pragma once
/// @file
/// Following a path with the holonomic base: the base drives toward a point a look-ahead
/// along the path, slows to stop on the goal, and turns to the goal's heading on the way
/// (a holonomic base need not face where it goes).

#include "librarian/hal/mobile_base.h"
#include "librarian/search/path_planner.h"

namespace librarian::search {

struct FollowerOptions {
  double max_speed = 0.5;            ///< m/s, in (0, 2]
  double max_acceleration = 0.5;     ///< m/s^2, in (0, 5]
  double max_turn_rate = 0.6;        ///< rad/s, in (0, 3]
  double look_ahead = 0.5;           ///< m along the path, in [0.05, 3]
  double position_gain = 1.5;        ///< 1/s, the final approach's, in (0, 10]
  double heading_gain = 1.5;         ///< 1/s, in (0, 10]
  double position_tolerance = 0.01;  ///< m: arrived within it, in (0, 0.5]
  double heading_tolerance = 0.01;   ///< rad: arrived within it, in (0, 0.5]
  /// m of path left beyond which the base faces the way it drives (its laser sees ahead, not
  /// behind); within it, the goal's heading. 0: always the goal's. In [0, 100].
  double face_travel_beyond = 1.0;
};

/// @throws InputError naming the field out of range.
void check_follower_options(const FollowerOptions& options);

class PathFollower {
 public:
  /// Follows `path` to its last waypoint, arriving with heading `goal_yaw` (rad).
  /// @throws InputError for options out of range or a path without waypoints.
  PathFollower(Path path, double goal_yaw, const FollowerOptions& options = {});

  /// The twist (base frame) to command for the next `period` s from `pose` (world); zero once
  /// arrived.
  hal::Twist2d command(const hal::Pose2d& pose, double period);
  /// Stops smoothly: the next commands slow down at the acceleration limit.
  hal::Twist2d brake(const hal::Pose2d& pose, double period);
  bool arrived() const { return arrived_; }
  const Path& path() const { return path_; }
  /// m from `pose` to the goal along the path (from the nearest point on it).
  double remaining(const hal::Pose2d& pose) const;
  /// The point the base drives toward from `pose`: look_ahead on along the path from the
  /// nearest point of the segment it is on (the goal, near the end).
  library::Point2 carrot(const hal::Pose2d& pose) const;

 private:
  hal::Twist2d to_base(const hal::Pose2d& pose, double wz) const;

  Path path_;
  double goal_yaw_;
  FollowerOptions options_;
  double vx_ = 0.0, vy_ = 0.0;  // the last command's velocity, world frame
  std::size_t segment_ = 0;     // the path's segment the base is on
  bool arrived_ = false;
};

}  // namespace librarian::search
