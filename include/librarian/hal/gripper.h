#pragma once
/// @file
/// The parallel-jaw gripper: width, speed and force.

#include "librarian/hal/hardware_component.h"

namespace librarian::hal {

/// Opening between the finger pads (m), its rate (m/s), and the grip force (N) measured by
/// the jaws' drive.
struct GripperState {
  Time stamp{0.0};
  double width = 0.0;
  double speed = 0.0;
  double force = 0.0;
};

/// Move the jaws to `width` at `speed`, pressing with at most `force`.
struct GripperCommand {
  double width = 0.0;
  double speed = 0.05;
  double force = 20.0;
};

/// Physical range of the gripper.
struct GripperLimits {
  double max_width = 0.0;
  double max_speed = 0.0;
  double max_force = 0.0;
};

class Gripper : public HardwareComponent {
 public:
  using HardwareComponent::HardwareComponent;

  virtual const GripperState& gripper_state() const = 0;
  virtual GripperLimits limits() const = 0;
  /// Stores the command the next write() sends; `error` outside the limits or non-finite.
  virtual ReturnStatus set_command(const GripperCommand& command) = 0;
};

}  // namespace librarian::hal
