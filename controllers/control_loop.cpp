#include "librarian/controllers/control_loop.h"

namespace librarian::controllers {

const char* to_string(LoopOutcome outcome) {
  switch (outcome) {
    case LoopOutcome::finished:
      return "finished";
    case LoopOutcome::timed_out:
      return "timed out";
    case LoopOutcome::device_error:
      return "device error";
    case LoopOutcome::rejected_command:
      return "command rejected";
  }
  return "unknown";
}

LoopResult run_arm_velocity_loop(hal::Robot& robot, const ArmVelocityCallback& callback, double period,
                                 double timeout) {
  if (!robot.arm || !robot.clock) {
    return {LoopOutcome::device_error, 0.0, 0, "the robot has no arm or no clock"};
  }
  hal::Clock& clock = *robot.clock;
  hal::Arm& arm = *robot.arm;
  const hal::Duration dt(period);
  const hal::Time start = clock.now();
  hal::Time next = start;
  LoopResult result;
  const auto stop_arm = [&] {
    arm.set_velocity_command(Eigen::VectorXd::Zero(arm.dof()));
    robot.write_all(clock.now(), dt);
  };
  for (;;) {
    std::string failed;
    if (robot.read_all(clock.now(), dt, &failed) != hal::ReturnStatus::ok) {
      result.outcome = LoopOutcome::device_error;
      result.detail = "read failed on " + failed;
      break;
    }
    const double elapsed = (clock.now() - start).count();
    if (elapsed > timeout) {
      result.outcome = LoopOutcome::timed_out;
      result.detail = "not done after " + std::to_string(timeout) + " s";
      break;
    }
    const std::optional<Eigen::VectorXd> command = callback(arm.joint_state(), elapsed);
    if (!command) break;
    if (arm.set_velocity_command(*command) != hal::ReturnStatus::ok) {
      result.outcome = LoopOutcome::rejected_command;
      result.detail = "the arm rejected the command (size, non-finite or beyond the velocity limits)";
      break;
    }
    if (robot.write_all(clock.now(), dt, &failed) != hal::ReturnStatus::ok) {
      result.outcome = LoopOutcome::device_error;
      result.detail = "write failed on " + failed;
      break;
    }
    ++result.cycles;
    next += dt;
    clock.wait_until(next);
  }
  stop_arm();
  result.duration = (clock.now() - start).count();
  return result;
}

}  // namespace librarian::controllers
