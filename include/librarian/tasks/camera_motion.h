#pragma once
/// @file
/// Putting a frame the arm carries (the camera, the tcp) at a pose: inverse kinematics from
/// the joints where they are, then the joint move.

#include <Eigen/Geometry>
#include <string>

#include "librarian/hal/robot.h"
#include "librarian/kinematics/arm_model.h"

namespace librarian::tasks {

/// How a move went.
struct MoveResult {
  bool ok = false;
  std::string why;  ///< for people, when not ok
};

/// Moves the arm so that its frame `frame` is at `base_T_goal` (in the arm's base frame):
/// inverse kinematics seeded with the joints where they are, then controllers::move_arm_to.
/// Not ok when no posture reaches the goal or the motion fails.
MoveResult move_frame_to(hal::Robot& robot, const kinematics::ArmModel& arm, const Eigen::Isometry3d& base_T_goal,
                         const std::string& frame);

}  // namespace librarian::tasks
