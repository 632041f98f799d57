#pragma once
/// @file
/// The `lcm` backend: the hardware interfaces over the LCM link to the robot's hardware-side
/// processes or to the twin that stands in for them (docs/messages.md). The client's clock is
/// the robot's: the arm status's stamps. Every wait is bounded: a link that goes quiet is a
/// device error within link_timeout, never a hang.

#include <memory>
#include <optional>
#include <string>

#include "librarian/bridge/lcm_link.h"
#include "librarian/drivers/rdt_force_torque_sensor.h"
#include "librarian/drivers/video_capture_stereo_camera.h"
#include "librarian/hal/laser_scanner.h"
#include "librarian/hal/robot.h"

namespace librarian::bridge {

/// How the client reaches the robot. Every field is also a key of the backend's
/// configuration (--robot-config), with these defaults.
struct LcmRobotOptions {
  /// The LCM provider URL (`provider`): the loopback multicast group of a twin on this machine
  /// by default.
  std::string provider = std::string(messages::kLoopbackProvider);
  /// Prefixed to every channel's name (`channel_prefix`): letters, digits and '_'.
  std::string channel_prefix;
  /// s, wall clock, in (0, 600]: how long configure() waits for the devices' first messages
  /// (`connect_timeout`).
  double connect_timeout = 5.0;
  /// s, wall clock, in (0, 60]: how long a wait for the robot's next state or frame may take
  /// before the link counts as lost (`link_timeout`). Once lost, every read is an error.
  double link_timeout = 1.0;
  /// s, the control period the arm expects between commands (`control_period`), in
  /// [0.0005, 0.02]: the PA-10's 2 ms.
  double control_period = 0.002;
  /// s of robot time, in [0, 1] (`command_hold`): while the client is late with its next arm
  /// or base command by a cycle or more (a camera frame being processed, a busy machine), the
  /// link's receiving thread sends the last one again at each new state, for at most this
  /// long after the client sent it; then the robot's own expiry stops the arm and the base.
  /// It bounds how long a stalled client's arm moves on at its last velocity. Never after a
  /// fault (an expiry, a stop, a refusal, a freeze) until the client commands again. 0: never.
  /// The arm's reporting an expiry is a device error unless the client's last command, when
  /// it began, was to hold still (or there was none): a client at rest may think as long as
  /// it likes.
  double command_hold = 0.05;
  /// A calibration.json file (`calibration`; hal/calibration_io.h) for the cameras; empty:
  /// the calibration the cameras publish on LIBRARIAN_CAMERA_INFO.
  std::string calibration;
  /// N and N m (`force_range`, `torque_range`): the wrist sensor's range, which it does not
  /// publish. Positive.
  double force_range = 200.0;
  double torque_range = 12.0;
  /// N (`gripper_max_force`): the jaws' strongest grip, which they do not publish (the
  /// simulated jaws' 40 N). Positive.
  double gripper_max_force = 40.0;
  /// Whether the robot has the base's laser scanner (`laser`): its client waits for the first
  /// sweep on LIBRARIAN_LASER_SCAN at configure. The librarian's base has one.
  bool laser = true;
  /// The scanner's pose on the base (`laser_mount: [x, y, yaw]`, m forward, m left, degrees),
  /// which the sweeps do not carry: the librarian's 0.25 m ahead of the base's centre,
  /// looking forward. Each within 2 m; yaw in [-180, 180].
  hal::Pose2d laser_mount{0.25, 0.0, 0.0};
  /// The wrist sensor read directly, not over LCM (`wrist_sensor: {driver: rdt, ...}`; the
  /// default `driver: lcm`): a network sensor over RDT, with drivers::RdtSensorConfig's
  /// fields as keys (address, port, counts_per_newton, counts_per_newton_metre,
  /// link_timeout, first_record_timeout, bias_on_activate).
  std::optional<drivers::RdtSensorConfig> rdt_wrist_sensor;
  /// The cameras read directly (`camera: {driver: video_capture, ...}`; the default `driver:
  /// lcm`): drivers::VideoCaptureStereoConfig's fields as keys (left, right, calibration,
  /// full_readout_factor, frame_rate).
  std::optional<drivers::VideoCaptureStereoConfig> video_capture_camera;
};

/// The link's counts of one robot made by make_lcm_robot, for tools and tests.
class LcmRobotLink : public hal::BackendState {
 public:
  /// What the link received so far, summed over its channels.
  virtual ChannelCounts totals() const = 0;
  /// Whether a wait ran past the link timeout: the robot is lost.
  virtual bool lost() const = 0;
};

/// The robot's devices over an LCM link opened with `options`. Not started: configure()
/// waits for the first messages. @throws InputError for options out of range,
/// hal::SetupError when the provider cannot be opened.
hal::Robot make_lcm_robot(const LcmRobotOptions& options);

/// The link behind `robot`, or nullptr when its backend is not `lcm`.
std::shared_ptr<LcmRobotLink> find_lcm_link(const hal::Robot& robot);

/// Reads the backend's configuration keys (LcmRobotOptions). Nothing real is driven unless
/// named: a device's `driver` other than lcm is an explicit choice. @throws InputError naming
/// `source`, the key and its line.
LcmRobotOptions lcm_robot_options(const YAML::Node& config, const std::string& source);

/// Registers "lcm" (its keys: LcmRobotOptions).
void register_lcm_backend(hal::BackendRegistry& registry);

}  // namespace librarian::bridge
