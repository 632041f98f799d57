#include "librarian/tasks/camera_motion.h"

#include "librarian/controllers/joint_motion.h"
#include "librarian/kinematics/inverse_kinematics.h"

namespace librarian::tasks {

MoveResult move_frame_to(hal::Robot& robot, const kinematics::ArmModel& arm, const Eigen::Isometry3d& base_T_goal,
                         const std::string& frame) {
  const kinematics::IkResult ik = kinematics::solve_ik(arm, base_T_goal, frame, robot.arm->joint_state().position);
  if (!ik.converged)
    return {false, "IK did not reach the view (" + std::to_string(ik.position_error * 1000.0) + " mm)"};
  const controllers::LoopResult move = controllers::move_arm_to(robot, ik.q);
  if (!move.ok())
    return {false, std::string("arm motion: ") + controllers::to_string(move.outcome) + ": " + move.detail};
  return {true, {}};
}

}  // namespace librarian::tasks
