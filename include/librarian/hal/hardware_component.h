#pragma once
/// @file
/// Lifecycle shared by every device (ros2_control's hardware component).

#include <string>

#include "librarian/hal/status.h"

namespace librarian::hal {

/// Where a device is in its lifecycle.
enum class LifecycleState { unconfigured, inactive, active };

/// Base of every device interface: configure, activate, then a cycle of read() and write(),
/// then deactivate. Transitions throw SetupError; read() and write() return a status.
class HardwareComponent {
 public:
  explicit HardwareComponent(std::string name) : name_(std::move(name)) {}
  virtual ~HardwareComponent() = default;
  HardwareComponent(const HardwareComponent&) = delete;
  HardwareComponent& operator=(const HardwareComponent&) = delete;

  const std::string& name() const { return name_; }
  LifecycleState state() const { return state_; }

  /// unconfigured -> inactive: open the device, read its description. Failures throw
  /// SetupError (InputError when the cause is bad input) naming the device.
  void configure();
  /// inactive -> active: the device accepts commands (the start guard lives here).
  void activate();
  /// active -> inactive: stop motion, hold. Safe to call in any state.
  void deactivate();

  /// Refreshes the state the device reports. `error` when unconfigured or the read failed;
  /// never throws.
  ReturnStatus read(Time now, Duration period);
  /// Sends the latest command. `error` when not active or the write failed; never throws.
  ReturnStatus write(Time now, Duration period);

 protected:
  virtual void on_configure() {}
  virtual void on_activate() {}
  virtual void on_deactivate() {}
  virtual ReturnStatus on_read(Time now, Duration period) = 0;
  virtual ReturnStatus on_write(Time now, Duration period) = 0;

 private:
  template <typename Transition>
  void guarded(const char* what, Transition transition);

  std::string name_;
  LifecycleState state_ = LifecycleState::unconfigured;
};

/// Name of a lifecycle state, for messages.
const char* to_string(LifecycleState state);

}  // namespace librarian::hal
