#pragma once
/// @file
/// Serves a robot's devices on the LCM link (docs/messages.md): the hardware side of the
/// wire. The twin serves the simulated robot with it; a deployment's bridge process serves
/// real drivers. The checks that keep the robot safe live here, the same whatever serves:
/// commands that are not finite, beyond the velocity limits or far from the measured state
/// at the start are refused; without a fresh command within the deadline the arm and the
/// base stop; the emergency stop halts everything until every source releases it.

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "librarian/bridge/lcm_link.h"
#include "librarian/hal/robot.h"
#include "librarian/kinematics/arm_model.h"

namespace librarian::bridge {

/// How the robot's time advances.
enum class Stepping {
  /// with the wall clock, `pace` robot seconds a wall second (a real robot's, at 1)
  paced,
  /// only when a client asks (LIBRARIAN_STEP_REQUEST), holding its commands: a simulation as
  /// fast as the client, step for step the same as driving the simulator in-process
  lockstep,
};

struct RobotServerOptions {
  std::string provider = std::string(messages::kLoopbackProvider);  ///< LCM URL
  std::string channel_prefix;  ///< before every channel's name: letters, digits, '_'
  Stepping stepping = Stepping::paced;
  /// robot seconds per wall second when paced, in (0, 10]: below 1 for a simulation slower
  /// than real time. For a simulated robot, whose clock steps when told: a real robot's
  /// clock runs at 1 whatever is asked, and serving it paced at another pace would count
  /// slips that are none.
  double pace = 1.0;
  /// s, the control period: the arm's servo cycle, in [0.0005, 0.02].
  double control_period = 0.002;
  /// cycles, in [1, 1000]: without a fresh arm or base command for this many periods of
  /// robot time, the arm and the base stop and the arm reports FAULT_COMMAND_EXPIRED.
  int expiry_cycles = 3;
  /// rad, in (0, 1]: the start guard. The first arm command, and the first after a stop, must
  /// put every joint within this of its measured position.
  double start_tolerance = 0.05;
  /// s of wall clock, >= 0: once a client has been heard, serving ends after this long
  /// without a command or step from it. 0: never.
  double idle_exit = 0.0;
  /// rad/s^2, >= 0: a command whose velocity differs from the last one taken by more than
  /// this times the period is refused (a jerk the servo should not be asked for). 0: not
  /// checked, the default: the grasp's own commands step by up to 2000 rad/s^2 today
  /// (docs/deployment.md), which a real arm should not be sent.
  double max_joint_acceleration = 0.0;
  /// N, > 0: a force on the wrist above this (the norm of the sensor's reading, the tool's
  /// weight included) freezes the arm, FAULT_FORCE_LIMIT, until the force is below it again
  /// and a command passes the start guard. Three quarters of the JR3's 200 N range.
  double force_limit = 150.0;
  /// the arm's joint limits (rad), one a joint: a command whose position reference is beyond
  /// a limit, or whose velocity drives a joint at a limit (within 1 mrad) further out, is
  /// refused. Empty: not checked (the twin gives the model's, kinematics::ArmModel::limits).
  std::vector<kinematics::JointLimits> joint_limits{};
  /// the cameras' full read-out, this many times finer than the decimated one (published
  /// with the calibration), in [1, 8].
  int full_readout_factor = 2;
};

/// What one serve() did.
struct ServeReport {
  std::int64_t steps = 0;             ///< control periods advanced
  std::int64_t frames = 0;            ///< stereo pairs published
  std::int64_t refused_commands = 0;  ///< non-finite, beyond the limits, or failing the start guard
  std::int64_t expirations = 0;       ///< times the arm or base stopped for want of a fresh command
  std::int64_t emergency_stops = 0;   ///< stops received (each source's each stop)
  std::int64_t force_freezes = 0;     ///< times the force limit froze the arm
  /// lockstep: steps whose arm command never came (lost on the way), taken with the one before
  std::int64_t lost_commands = 0;
  /// paced: times serving fell behind the wall clock by more than a cycle (a render, a slow
  /// step) and, a simulated robot's time standing still for it, did not race to catch up;
  /// and the wall seconds lost in all
  std::int64_t slips = 0;
  double slipped_time = 0.0;
  double peak_joint_acceleration = 0.0;  ///< rad/s^2, the largest between commands taken
  double peak_force = 0.0;               ///< N, the largest force the wrist read
  ChannelCounts received;                ///< the link's counts over every channel
  double robot_time = 0.0;               ///< s, at the end
  std::string failure;                   ///< why serving ended early (a device error); empty otherwise
};

/// Serves `robot` (started; it stays the caller's) on the link. Not thread-safe: serve()
/// runs the link on its caller's thread.
class RobotServer {
 public:
  /// @throws InputError for options out of range, hal::SetupError when the provider cannot
  /// be opened.
  RobotServer(hal::Robot& robot, RobotServerOptions options);
  ~RobotServer();
  RobotServer(const RobotServer&) = delete;
  RobotServer& operator=(const RobotServer&) = delete;

  /// Serves until `stop` is set, the client has been idle for options.idle_exit, or a device
  /// fails; stops the arm and the base before it returns.
  ServeReport serve(const std::atomic<bool>& stop);

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace librarian::bridge
