#pragma once
/// @file
/// One sweep of the base's planar laser scanner, as its driver reports it (the contract of
/// laser_scan_t on the wire).

#include <vector>

#include "librarian/hal/status.h"

namespace librarian::hal {

/// Ranges at evenly spaced bearings, counter-clockwise from the scanner's x axis.
struct LaserScan {
  Time stamp{0.0};               ///< the first range's time
  double angle_min = 0.0;        ///< rad, bearing of ranges[0]
  double angle_increment = 0.0;  ///< rad between ranges, > 0
  double range_min = 0.05;       ///< m, nearer readings are invalid
  double range_max = 8.0;        ///< m, farther readings (and range_max itself: no return) are invalid
  std::vector<double> ranges;    ///< m

  double bearing(std::size_t i) const { return angle_min + angle_increment * static_cast<double>(i); }
  /// A return from a surface: within (range_min, range_max) and finite.
  bool valid(std::size_t i) const { return ranges[i] > range_min && ranges[i] < range_max; }
};

}  // namespace librarian::hal
