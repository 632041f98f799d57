#pragma once
/// @file
/// The six-axis wrist force/torque sensor.

#include <Eigen/Core>

#include "librarian/hal/hardware_component.h"

namespace librarian::hal {

/// Force (N) and torque (N m) in the sensor's measurement frame, as the device reports them:
/// with its offsets, noise, and the weight of whatever hangs below it.
struct Wrench {
  Time stamp{0.0};
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
};

/// A JR3-class sensor. It has no commands; write() is a no-op that reports ok.
class ForceTorqueSensor : public HardwareComponent {
 public:
  using HardwareComponent::HardwareComponent;

  virtual const Wrench& wrench() const = 0;
  /// Largest |force| (N) and |torque| (N m) per axis the sensor measures.
  virtual Eigen::Vector2d range() const = 0;
};

}  // namespace librarian::hal
