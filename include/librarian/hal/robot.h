#pragma once
/// @file
/// The whole robot as its devices, and the registry that builds it from a backend name.

#include <yaml-cpp/yaml.h>

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "librarian/hal/arm.h"
#include "librarian/hal/clock.h"
#include "librarian/hal/force_torque_sensor.h"
#include "librarian/hal/gripper.h"
#include "librarian/hal/laser_scanner.h"
#include "librarian/hal/mobile_base.h"
#include "librarian/hal/stereo_camera.h"

namespace librarian::hal {

/// What a backend shares among the devices of one robot (a connection, a simulated world).
/// Code above the interfaces never looks inside; a backend's own tools may find theirs with
/// dynamic_cast.
class BackendState {
 public:
  virtual ~BackendState() = default;
};

/// Every device of the librarian robot, behind its interface. Vision, search and the
/// controllers see the robot only through this.
struct Robot {
  std::unique_ptr<Arm> arm;
  std::unique_ptr<MobileBase> base;
  std::unique_ptr<Gripper> gripper;
  std::unique_ptr<ForceTorqueSensor> wrist_sensor;
  std::unique_ptr<StereoCamera> camera;
  /// The base's laser; null on a robot without one, which navigates by its odometry alone.
  std::unique_ptr<LaserScanner> laser;
  std::unique_ptr<Clock> clock;
  /// Keeps whatever the backend shares among its devices alive as long as they are.
  std::shared_ptr<BackendState> backend_state;

  /// The devices in lifecycle order (base, arm, gripper, sensor, camera, laser).
  std::vector<HardwareComponent*> components() const;
  /// Configures then activates every device; when one fails, those already active are
  /// deactivated again. @throws SetupError (InputError for bad input) naming the device.
  void start();
  /// Deactivates every device (safe to call twice).
  void stop();
  /// read() on every device; the first failing device's name goes to `failed` if given.
  ReturnStatus read_all(Time now, Duration period, std::string* failed = nullptr);
  /// write() on every device.
  ReturnStatus write_all(Time now, Duration period, std::string* failed = nullptr);
};

/// Builds a Robot from a backend's configuration: a YAML mapping whose keys are the
/// backend's, and the name of where it came from (a file, for messages; empty when built in).
using BackendFactory = std::function<Robot(const YAML::Node& config, const std::string& source)>;

/// Backends by name, chosen at run time (OpenCV videoio's registry). The application owns
/// one and registers what it links; there is no global instance.
class BackendRegistry {
 public:
  /// @throws SetupError when `name` is taken.
  void add(const std::string& name, BackendFactory factory);
  /// The robot of backend `name`, not yet started. @throws InputError naming the registered
  /// backends when `name` is not one of them, and whatever the backend's factory throws
  /// (InputError for a bad configuration, naming `source`).
  Robot create(const std::string& name, const YAML::Node& config, const std::string& source = "") const;
  bool has(const std::string& name) const { return factories_.count(name) != 0; }
  std::vector<std::string> names() const;

 private:
  std::map<std::string, BackendFactory> factories_;
};

}  // namespace librarian::hal
