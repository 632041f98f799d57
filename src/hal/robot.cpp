#include "librarian/hal/robot.h"

#include "librarian/common/error.h"

namespace librarian::hal {

std::vector<HardwareComponent*> Robot::components() const {
  std::vector<HardwareComponent*> all;
  for (HardwareComponent* c : std::initializer_list<HardwareComponent*>{
           base.get(), arm.get(), gripper.get(), wrist_sensor.get(), camera.get(), laser.get()}) {
    if (c != nullptr) all.push_back(c);
  }
  return all;
}

void Robot::start() {
  try {
    for (HardwareComponent* c : components()) {
      if (c->state() == LifecycleState::unconfigured) c->configure();
    }
    for (HardwareComponent* c : components()) {
      if (c->state() == LifecycleState::inactive) c->activate();
    }
  } catch (...) {
    // all or nothing: what was already activated stops again
    stop();
    throw;
  }
}

void Robot::stop() {
  for (HardwareComponent* c : components()) c->deactivate();
}

namespace {
template <typename Call>
ReturnStatus for_each_device(const std::vector<HardwareComponent*>& devices, std::string* failed, Call call) {
  ReturnStatus status = ReturnStatus::ok;
  for (HardwareComponent* c : devices) {
    if (call(*c) != ReturnStatus::ok && status == ReturnStatus::ok) {
      status = ReturnStatus::error;
      if (failed != nullptr) *failed = c->name();
    }
  }
  return status;
}
}  // namespace

ReturnStatus Robot::read_all(Time now, Duration period, std::string* failed) {
  return for_each_device(components(), failed, [&](HardwareComponent& c) { return c.read(now, period); });
}

ReturnStatus Robot::write_all(Time now, Duration period, std::string* failed) {
  return for_each_device(components(), failed, [&](HardwareComponent& c) { return c.write(now, period); });
}

void BackendRegistry::add(const std::string& name, BackendFactory factory) {
  if (!factories_.emplace(name, std::move(factory)).second) {
    throw SetupError("backend registry: '" + name + "' is registered twice");
  }
}

Robot BackendRegistry::create(const std::string& name, const YAML::Node& config, const std::string& source) const {
  const auto found = factories_.find(name);
  if (found == factories_.end()) {
    std::string known;
    for (const auto& [key, factory] : factories_) known += (known.empty() ? "" : ", ") + key;
    throw InputError("unknown robot backend '" + name + "' (registered: " + known + ")");
  }
  return found->second(config, source);
}

std::vector<std::string> BackendRegistry::names() const {
  std::vector<std::string> all;
  for (const auto& [key, factory] : factories_) all.push_back(key);
  return all;
}

}  // namespace librarian::hal
