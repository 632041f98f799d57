#include "librarian/tasks/base_motion.h"

#include <cmath>

#include <fmt/format.h>

#include "librarian/controllers/control_loop.h"

namespace librarian::tasks {
namespace {

constexpr double kPeriod = 0.002;  // s, the robot's control cycle

double distance(const hal::Pose2d& a, const hal::Pose2d& b) { return std::hypot(a.x - b.x, a.y - b.y); }

// the loop that holds the arm while `twist_for` commands the base each cycle, until it says
// the move is over (nullopt)
template <typename TwistFor>
BaseMoveResult drive(hal::Robot& robot, double timeout, TwistFor twist_for) {
  BaseMoveResult result;
  const Eigen::VectorXd hold = Eigen::VectorXd::Zero(robot.arm->dof());
  hal::Pose2d last = robot.base->odometry().pose;
  bool done = false;
  const controllers::LoopResult loop = controllers::run_arm_velocity_loop(
      robot,
      [&](const hal::JointState&, double) -> std::optional<Eigen::VectorXd> {
        const hal::Pose2d now = robot.base->odometry().pose;
        result.travelled += distance(last, now);
        last = now;
        const std::optional<hal::Twist2d> twist = twist_for(result);
        if (!twist) {
          done = true;
          return std::nullopt;
        }
        if (robot.base->set_twist_command(*twist) != hal::ReturnStatus::ok) {
          result.why = "the base refused the twist";
          return std::nullopt;
        }
        return hold;
      },
      kPeriod, timeout);
  robot.base->set_twist_command({});
  robot.write_all(robot.clock->now(), hal::Duration(kPeriod));
  result.seconds = loop.duration;
  result.ok = done && result.why.empty();
  if (!result.ok && result.why.empty()) result.why = loop.ok() ? "the move did not end" : loop.detail;
  return result;
}

}  // namespace

BaseMoveResult move_base_to(hal::Robot& robot, const hal::Pose2d& goal, const search::FollowerOptions& options,
                            double timeout) {
  const hal::Pose2d start = robot.base->odometry().pose;
  search::PathFollower follower(search::Path{{{start.x, start.y}, {goal.x, goal.y}}}, goal.yaw, options);
  BaseMoveResult result = drive(robot, timeout, [&](BaseMoveResult&) -> std::optional<hal::Twist2d> {
    const hal::Twist2d twist = follower.command(robot.base->odometry().pose, kPeriod);
    if (follower.arrived()) return std::nullopt;
    return twist;
  });
  if (!result.ok && result.why == "the move did not end") {
    result.why = fmt::format("the base did not reach its goal within {:.0f} s", timeout);
  }
  return result;
}

BaseMoveResult navigate_to(hal::Robot& robot, search::Navigator& navigator, const hal::Pose2d& goal, double timeout) {
  if (!navigator.go_to(goal)) {
    BaseMoveResult result;
    result.why = fmt::format("no path to ({:.2f}, {:.2f}) on the map", goal.x, goal.y);
    return result;
  }
  BaseMoveResult result = drive(robot, timeout, [&](BaseMoveResult& progress) -> std::optional<hal::Twist2d> {
    hal::LaserScan scan;
    const bool scanned = robot.laser && robot.laser->take_scan(scan);
    const search::NavigationStep step = navigator.step(robot.base->odometry().pose, scanned ? &scan : nullptr, kPeriod);
    if (step.state == search::NavigationState::arrived || step.state == search::NavigationState::no_path) {
      return std::nullopt;
    }
    progress.stops += step.state == search::NavigationState::blocked ? 1 : 0;
    return step.command;
  });
  if (result.ok && navigator.state() == search::NavigationState::no_path) {
    result.ok = false;
    result.why = "the way is closed: no path around what blocks it";
  }
  if (!result.ok && result.why == "the move did not end") {
    result.why = fmt::format("the base did not reach its goal within {:.0f} s", timeout);
  }
  return result;
}

BaseMoveResult NavigatingMover::move_to(hal::Robot& robot, const hal::Pose2d& goal) {
  BaseMoveResult result = navigate_to(robot, navigator_, goal);
  odometry_at_belief_ = robot.base->odometry().pose;
  belief_ = navigator_.belief();
  moved_ = true;
  return result;
}

hal::Pose2d NavigatingMover::to_map(const hal::Pose2d& odometry) const {
  if (!moved_) return navigator_.belief();
  // the belief where the last move ended, carried on by the odometry since
  return search::compose(belief_, search::odometry_increment(odometry_at_belief_, odometry));
}

hal::Pose2d NavigatingMover::map_pose(const hal::Robot& robot) const { return to_map(robot.base->odometry().pose); }

}  // namespace librarian::tasks
