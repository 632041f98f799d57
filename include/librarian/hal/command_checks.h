#pragma once
/// @file
/// The checks every backend makes of a command before it takes it, the same everywhere: a
/// command out of range is refused, never clipped.

#include <Eigen/Core>

#include "librarian/hal/gripper.h"
#include "librarian/hal/mobile_base.h"

namespace librarian::hal {

/// Joint velocities the arm takes: as many as `limits`, finite, each within its limit (rad/s).
bool within_velocity_limits(const Eigen::VectorXd& velocity, const Eigen::VectorXd& limits);

/// A twist the base takes: finite, each component within its limit.
bool within_twist_limits(const Twist2d& twist, const Twist2d& limits);

/// A jaws' command the gripper takes: finite, the width in [0, max_width], the speed in
/// (0, max_speed], the force in [0, max_force].
bool within_gripper_limits(const GripperCommand& command, const GripperLimits& limits);

}  // namespace librarian::hal
