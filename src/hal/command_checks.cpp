#include "librarian/hal/command_checks.h"

#include <cmath>

namespace librarian::hal {

bool within_velocity_limits(const Eigen::VectorXd& velocity, const Eigen::VectorXd& limits) {
  return velocity.size() == limits.size() && velocity.allFinite() &&
         (velocity.size() == 0 || (velocity.cwiseAbs() - limits).maxCoeff() <= 1e-12);
}

bool within_twist_limits(const Twist2d& twist, const Twist2d& limits) {
  // NaN fails every comparison, so it is refused with the rest
  return std::abs(twist.vx) <= limits.vx && std::abs(twist.vy) <= limits.vy && std::abs(twist.wz) <= limits.wz;
}

bool within_gripper_limits(const GripperCommand& command, const GripperLimits& limits) {
  return command.width >= 0.0 && command.width <= limits.max_width && command.speed > 0.0 &&
         command.speed <= limits.max_speed && command.force >= 0.0 && command.force <= limits.max_force;
}

}  // namespace librarian::hal
