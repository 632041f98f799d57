#pragma once
/// @file
/// Return status and time types of the hardware cycle.

#include <chrono>
#include <stdexcept>
#include <string>

namespace librarian::hal {

/// Result of read() and write() inside the control cycle; they never throw (ros2_control's
/// return_type). `error` means the device could not do it this cycle; the caller decides
/// whether to retry, stop or deactivate.
enum class ReturnStatus { ok, error };

/// Time since the start of the run, as the robot's clock reports it (simulated or real).
using Time = std::chrono::duration<double>;
/// Length of one control period.
using Duration = std::chrono::duration<double>;

/// A setup failure: a device that cannot be configured or activated, an unknown backend, a
/// transition asked in the wrong state. Thrown only outside the control cycle.
class SetupError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace librarian::hal
