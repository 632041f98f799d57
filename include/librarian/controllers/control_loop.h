#pragma once
/// @file
/// Control as a callback (libfranka's pattern): the loop reads the robot, asks the callback
/// for a command, writes it, and waits for the next cycle on the robot's clock.

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>

#include "librarian/hal/robot.h"

namespace librarian::controllers {

/// How a loop ended.
enum class LoopOutcome { finished, timed_out, device_error, rejected_command };

struct LoopResult {
  LoopOutcome outcome = LoopOutcome::finished;
  double duration = 0.0;  ///< s of robot time
  int cycles = 0;
  std::string detail;  ///< what went wrong, empty when finished
  bool ok() const { return outcome == LoopOutcome::finished; }
};

/// Returns the joint velocities for this cycle, or nullopt when the motion is done.
using ArmVelocityCallback = std::function<std::optional<Eigen::VectorXd>(const hal::JointState& state, double elapsed)>;

/// Runs `callback` every `period` seconds until it returns nullopt, a device fails, or
/// `timeout` seconds pass. The arm gets a zero command when the loop ends for any reason.
LoopResult run_arm_velocity_loop(hal::Robot& robot, const ArmVelocityCallback& callback, double period, double timeout);

const char* to_string(LoopOutcome outcome);

}  // namespace librarian::controllers
