#pragma once
/// @file
/// Moving the base, written once against the robot's interfaces: along a straight line by
/// its odometry (short moves before a bookcase), or by the navigator on the library map with
/// the laser when the robot has one. The arm holds still meanwhile.

#include <string>

#include "librarian/hal/robot.h"
#include "librarian/search/navigator.h"
#include "librarian/search/path_follower.h"

namespace librarian::tasks {

/// How a base move went.
struct BaseMoveResult {
  bool ok = false;
  std::string why;         ///< for people, when not ok
  double travelled = 0.0;  ///< m, by the odometry
  double seconds = 0.0;    ///< of the robot's clock
  int stops = 0;           ///< cycles stopped for something in the way
};

/// Drives the base along the straight line from where its odometry says it is to `goal`
/// (odometry frame), arriving with the goal's heading. Not ok on a timeout (s) or a device
/// failure. @throws InputError for follower options out of range.
BaseMoveResult move_base_to(hal::Robot& robot, const hal::Pose2d& goal, const search::FollowerOptions& options = {},
                            double timeout = 60.0);

/// Drives the base to `goal` (map frame) with `navigator`, whose belief it keeps; the laser's
/// scans when the robot has a laser. Not ok when there is no path, on a timeout (s) or a
/// device failure.
BaseMoveResult navigate_to(hal::Robot& robot, search::Navigator& navigator, const hal::Pose2d& goal,
                           double timeout = 300.0);

/// Moves the base to poses of the library map, and says where on the map the base is: the
/// search's and the fetch's legs. The map's frame and the odometry's differ by the odometry's
/// drift; a mover that localizes knows by how much.
class BaseMover {
 public:
  virtual ~BaseMover() = default;
  virtual BaseMoveResult move_to(hal::Robot& robot, const hal::Pose2d& goal) = 0;
  /// Where the base is on the map, by its odometry now.
  virtual hal::Pose2d map_pose(const hal::Robot& robot) const = 0;
  /// The map's pose of an odometry pose (the current correction applied).
  virtual hal::Pose2d to_map(const hal::Pose2d& odometry) const = 0;
};

/// Straight lines by odometry: the map is taken to be the odometry's frame.
class OdometryMover final : public BaseMover {
 public:
  explicit OdometryMover(search::FollowerOptions options = {}) : options_(options) {}
  BaseMoveResult move_to(hal::Robot& robot, const hal::Pose2d& goal) override {
    return move_base_to(robot, goal, options_);
  }
  hal::Pose2d map_pose(const hal::Robot& robot) const override { return robot.base->odometry().pose; }
  hal::Pose2d to_map(const hal::Pose2d& odometry) const override { return odometry; }

 private:
  search::FollowerOptions options_;
};

/// The navigator's paths on the map, localized by the laser where the robot has one.
class NavigatingMover final : public BaseMover {
 public:
  /// `navigator` must outlive this.
  explicit NavigatingMover(search::Navigator& navigator) : navigator_(navigator) {}
  BaseMoveResult move_to(hal::Robot& robot, const hal::Pose2d& goal) override;
  hal::Pose2d map_pose(const hal::Robot& robot) const override;
  hal::Pose2d to_map(const hal::Pose2d& odometry) const override;

 private:
  search::Navigator& navigator_;
  hal::Pose2d odometry_at_belief_;  // the odometry's pose when the belief was last taken
  hal::Pose2d belief_;
  bool moved_ = false;
};

}  // namespace librarian::tasks
