#include "librarian/hal/hardware_component.h"

#include "librarian/common/error.h"

namespace librarian::hal {

const char* to_string(LifecycleState state) {
  switch (state) {
    case LifecycleState::unconfigured:
      return "unconfigured";
    case LifecycleState::inactive:
      return "inactive";
    case LifecycleState::active:
      return "active";
  }
  return "unknown";
}

template <typename Transition>
void HardwareComponent::guarded(const char* what, Transition transition) {
  // setup failures name the device; bad input stays bad input (exit 2), the rest is SetupError
  try {
    transition();
  } catch (const SetupError&) {
    throw;
  } catch (const InputError& e) {
    throw InputError(name_ + ": " + what + ": " + e.what());
  } catch (const std::exception& e) {
    throw SetupError(name_ + ": " + what + " failed: " + e.what());
  }
}

void HardwareComponent::configure() {
  if (state_ != LifecycleState::unconfigured) {
    throw SetupError(name_ + ": configure() needs state unconfigured, it is " + to_string(state_));
  }
  guarded("configure", [this] { on_configure(); });
  state_ = LifecycleState::inactive;
}

void HardwareComponent::activate() {
  if (state_ != LifecycleState::inactive) {
    throw SetupError(name_ + ": activate() needs state inactive, it is " + to_string(state_));
  }
  guarded("activate", [this] { on_activate(); });
  state_ = LifecycleState::active;
}

void HardwareComponent::deactivate() {
  if (state_ != LifecycleState::active) return;
  // a device that cannot stop cleanly is still taken out of the cycle
  try {
    on_deactivate();
  } catch (const std::exception&) {
  }
  state_ = LifecycleState::inactive;
}

ReturnStatus HardwareComponent::read(Time now, Duration period) {
  if (state_ == LifecycleState::unconfigured) return ReturnStatus::error;
  // the cycle never throws: a backend that does is reported as a failed read
  try {
    return on_read(now, period);
  } catch (const std::exception&) {
    return ReturnStatus::error;
  }
}

ReturnStatus HardwareComponent::write(Time now, Duration period) {
  if (state_ != LifecycleState::active) return ReturnStatus::error;
  try {
    return on_write(now, period);
  } catch (const std::exception&) {
    return ReturnStatus::error;
  }
}

}  // namespace librarian::hal
