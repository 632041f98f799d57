#include "librarian/hal/hardware_component.h"

namespace librarian::hal {

const char* to_string(LifecycleState state) {
  switch (state) {
    case LifecycleState::unconfigured: return "unconfigured";
    case LifecycleState::inactive: return "inactive";
    case LifecycleState::active: return "active";
  }
  return "unknown";
}

void HardwareComponent::configure() {
  if (state_ != LifecycleState::unconfigured) {
    throw SetupError(name_ + ": configure() needs state unconfigured, it is " + to_string(state_));
  }
  on_configure();
  state_ = LifecycleState::inactive;
}

void HardwareComponent::activate() {
  if (state_ != LifecycleState::inactive) {
    throw SetupError(name_ + ": activate() needs state inactive, it is " + to_string(state_));
  }
  on_activate();
  state_ = LifecycleState::active;
}

void HardwareComponent::deactivate() {
  if (state_ != LifecycleState::active) return;
  on_deactivate();
  state_ = LifecycleState::inactive;
}

ReturnStatus HardwareComponent::read(Time now, Duration period) {
  if (state_ == LifecycleState::unconfigured) return ReturnStatus::error;
  return on_read(now, period);
}

ReturnStatus HardwareComponent::write(Time now, Duration period) {
  if (state_ != LifecycleState::active) return ReturnStatus::error;
  return on_write(now, period);
}

}  // namespace librarian::hal
