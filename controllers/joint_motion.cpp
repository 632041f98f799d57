#include "librarian/controllers/joint_motion.h"

#include <cmath>
#include <string>

#include "librarian/common/error.h"

namespace librarian::controllers {

LoopResult move_arm_to(hal::Robot& robot, const Eigen::VectorXd& target, const JointMoveOptions& options) {
  if (!robot.arm || target.size() != robot.arm->dof()) {
    return {LoopOutcome::rejected_command, 0.0, 0, "the target has " + std::to_string(target.size()) + " joints"};
  }
  const Eigen::VectorXd limit = options.speed_fraction * robot.arm->velocity_limits();
  return run_arm_velocity_loop(
      robot,
      [&](const hal::JointState& state, double) -> std::optional<Eigen::VectorXd> {
        const Eigen::VectorXd error = target - state.position;
        if (error.cwiseAbs().maxCoeff() < options.tolerance &&
            state.velocity.cwiseAbs().maxCoeff() < options.settle_velocity) {
          return std::nullopt;
        }
        return (options.gain * error).cwiseMax(-limit).cwiseMin(limit);
      },
      options.period, options.timeout);
}

std::vector<Eigen::VectorXd> joint_move_path(const Eigen::VectorXd& start, const Eigen::VectorXd& target,
                                             const Eigen::VectorXd& velocity_limits, const JointMoveOptions& options,
                                             int every) {
  if (start.size() != target.size() || start.size() != velocity_limits.size() || every < 1)
    throw InputError("joint_move_path: start, target and limits must have one value a joint, and every >= 1");
  const Eigen::VectorXd limit = options.speed_fraction * velocity_limits;
  std::vector<Eigen::VectorXd> path{start};
  Eigen::VectorXd q = start;
  const int steps = static_cast<int>(std::ceil(options.timeout / options.period));
  for (int step = 1; step <= steps; ++step) {
    const Eigen::VectorXd error = target - q;
    // ideal joints: the velocity commanded is the velocity had, so it settles with the error
    if (error.cwiseAbs().maxCoeff() < options.tolerance) break;
    q += options.period * (options.gain * error).cwiseMax(-limit).cwiseMin(limit);
    if (step % every == 0) path.push_back(q);
  }
  if (!path.back().isApprox(q, 0.0)) path.push_back(q);
  return path;
}

Eigen::Isometry3d look_at_from_base(const Eigen::Vector3d& target_world, double distance, const hal::Pose2d& base) {
  const Eigen::Isometry3d world_T_base =
      Eigen::Translation3d(base.x, base.y, 0.0) * Eigen::AngleAxisd(base.yaw, Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d target = world_T_base.inverse() * target_world;
  // look along the horizontal line from the base origin to the target
  Eigen::Vector3d forward(target.x(), target.y(), 0.0);
  forward = forward.norm() > 1e-9 ? forward.normalized() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d down = -Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d right = down.cross(forward);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear().col(0) = right;
  pose.linear().col(1) = down;
  pose.linear().col(2) = forward;
  pose.translation() = target - distance * forward;
  return pose;
}

}  // namespace librarian::controllers
