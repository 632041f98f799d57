#include "librarian/tasks/robot_session.h"

#include "librarian/common/error.h"

namespace librarian::tasks {

void start_robot(hal::Robot& robot) {
  robot.start();
  if (robot.read_all(robot.clock->now(), hal::Duration(0.002)) != hal::ReturnStatus::ok) {
    throw RuntimeError("the robot's first read failed");
  }
}

RobotReadings readings_of(const hal::Robot& robot) { return {robot.arm->joint_state(), robot.base->odometry()}; }

Eigen::Isometry3d planar_pose(double x, double y, double yaw) {
  return Eigen::Translation3d(x, y, 0.0) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
}

Eigen::Isometry3d world_T_base(const hal::Pose2d& pose) { return planar_pose(pose.x, pose.y, pose.yaw); }

Eigen::Isometry3d world_T_frame(const RobotReadings& readings, const kinematics::ArmModel& arm,
                                const std::string& frame, const Eigen::Isometry3d& frame_T_target) {
  return world_T_base(readings.odometry.pose) * arm.forward(readings.joints.position, frame) * frame_T_target;
}

}  // namespace librarian::tasks
