#pragma once
/// @file
/// Joint-space moves and camera pointing, the robot's simplest motions.

#include <Eigen/Geometry>
#include <vector>

#include "librarian/controllers/control_loop.h"
#include "librarian/hal/mobile_base.h"
#include "librarian/kinematics/arm_model.h"

namespace librarian::controllers {

struct JointMoveOptions {
  double gain = 4.0;              ///< 1/s, velocity = gain * error
  double speed_fraction = 0.8;    ///< of each joint's velocity limit
  double tolerance = 1e-4;        ///< rad, on every joint
  double settle_velocity = 1e-3;  ///< rad/s, on every joint
  double period = 0.002;          ///< s (the PA-10's 500 Hz)
  double timeout = 20.0;          ///< s
};

/// Drives the arm to `target` (rad) with velocity commands and waits until it settles there.
LoopResult move_arm_to(hal::Robot& robot, const Eigen::VectorXd& target, const JointMoveOptions& options = {});

/// The postures move_arm_to passes through from `start` to `target`, as its velocity law
/// drives ideal joints (each at `velocity_limits` times options.speed_fraction at most), one
/// every `every` control periods and the last where it settles or times out: a preview of
/// the sweep, to check what the arm will pass through. @throws InputError for sizes that
/// differ or `every` below 1.
std::vector<Eigen::VectorXd> joint_move_path(const Eigen::VectorXd& start, const Eigen::VectorXd& target,
                                             const Eigen::VectorXd& velocity_limits,
                                             const JointMoveOptions& options = {}, int every = 10);

/// The pose, in the mobile base's frame, of an optical frame that looks horizontally at
/// `target_world` from `distance` metres, image rows horizontal, along the line from the
/// base to the target. `base` is the base's odometry pose (the world frame is odometry's).
Eigen::Isometry3d look_at_from_base(const Eigen::Vector3d& target_world, double distance, const hal::Pose2d& base);

}  // namespace librarian::controllers
