#pragma once
/// @file
/// The base's planar laser scanner: scans at its own rate, taken by the navigation.

#include "librarian/hal/hardware_component.h"
#include "librarian/hal/laser_scan.h"
#include "librarian/hal/mobile_base.h"

namespace librarian::hal {

class LaserScanner : public HardwareComponent {
 public:
  using HardwareComponent::HardwareComponent;

  /// Moves the scan completed since the last call into `scan`; false (and `scan` as it was)
  /// when none has been.
  virtual bool take_scan(LaserScan& scan) = 0;
  /// The scanner's pose on the base: m forward, m left, rad.
  virtual Pose2d mount() const = 0;
};

}  // namespace librarian::hal
