#pragma once
/// @file
/// The holonomic mobile base: odometry in, planar twist out.

#include "librarian/hal/hardware_component.h"

namespace librarian::hal {

/// A planar pose (m, m, rad) in the odometry frame.
struct Pose2d {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

/// A planar velocity in the base's own frame (m/s forward, m/s left, rad/s).
struct Twist2d {
  double vx = 0.0;
  double vy = 0.0;
  double wz = 0.0;
};

/// Odometry as the base's wheel encoders report it.
struct Odometry {
  Time stamp{0.0};
  Pose2d pose;
  Twist2d twist;
};

/// A holonomic base (Nomad XR4000 class) commanded by body-frame twists.
class MobileBase : public HardwareComponent {
 public:
  using HardwareComponent::HardwareComponent;

  virtual const Odometry& odometry() const = 0;
  /// Largest |vx|, |vy| (m/s) and |wz| (rad/s) the base accepts.
  virtual Twist2d twist_limits() const = 0;
  /// Stores the twist the next write() sends; `error` beyond the limits or non-finite.
  virtual ReturnStatus set_twist_command(const Twist2d& twist) = 0;
};

}  // namespace librarian::hal
