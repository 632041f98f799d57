#pragma once
/// @file
/// The robot's clock: what a control loop waits on between cycles.

#include "librarian/hal/status.h"

namespace librarian::hal {

/// Real hardware sleeps until the next cycle; the simulator advances physics to it. A loop
/// written against this interface runs unchanged on both.
class Clock {
 public:
  virtual ~Clock() = default;
  virtual Time now() const = 0;
  /// Returns once the robot's time has reached `time` (at once when it already has).
  virtual ReturnStatus wait_until(Time time) = 0;
};

}  // namespace librarian::hal
