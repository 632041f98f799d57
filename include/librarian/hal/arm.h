#pragma once
/// @file
/// The arm interface: joint state in, joint velocity commands out.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "librarian/hal/hardware_component.h"

namespace librarian::hal {

/// Joint positions (rad), velocities (rad/s) and measured efforts (N m), stamped with the
/// robot clock's time of the read that produced them.
struct JointState {
  Time stamp{0.0};
  Eigen::VectorXd position;
  Eigen::VectorXd velocity;
  Eigen::VectorXd effort;
};

/// A velocity-commanded arm (the PA-10's servo loop takes joint velocities at 500 Hz and
/// brakes when commands stop). Commands beyond the velocity limits are rejected, not clipped
/// silently: set_velocity_command returns error and the previous command stays.
class Arm : public HardwareComponent {
 public:
  using HardwareComponent::HardwareComponent;

  virtual const std::vector<std::string>& joint_names() const = 0;
  /// Velocity limit of each joint (rad/s), in joint_names() order.
  virtual const Eigen::VectorXd& velocity_limits() const = 0;
  int dof() const { return static_cast<int>(joint_names().size()); }

  /// The state of the last successful read().
  virtual const JointState& joint_state() const = 0;
  /// Stores the command the next write() sends. `error` for a wrong size, a non-finite entry
  /// or a value beyond the velocity limits.
  virtual ReturnStatus set_velocity_command(const Eigen::VectorXd& velocity) = 0;
};

}  // namespace librarian::hal
