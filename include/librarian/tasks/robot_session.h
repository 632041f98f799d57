#pragma once
/// @file
/// A robot owned for the length of a task: started once, stopped on every way out.

#include <Eigen/Geometry>
#include <utility>

#include "librarian/hal/robot.h"
#include "librarian/kinematics/arm_model.h"

namespace librarian::tasks {

/// Holds a robot and stops it (every device deactivated) when it goes out of scope, whatever
/// ended the task.
class RobotSession {
 public:
  explicit RobotSession(hal::Robot&& robot) : robot_(std::move(robot)) {}
  ~RobotSession() { robot_.stop(); }
  RobotSession(const RobotSession&) = delete;
  RobotSession& operator=(const RobotSession&) = delete;

  hal::Robot& robot() { return robot_; }
  const hal::Robot& robot() const { return robot_; }

 private:
  hal::Robot robot_;
};

/// Configures and activates every device, then reads them once so that their states are
/// fresh. @throws hal::SetupError (InputError for bad input) from the lifecycle, RuntimeError
/// when the first read fails.
void start_robot(hal::Robot& robot);

/// What the robot's own sensors say of where it is: its joints and its base's odometry. A
/// copy, for observers that must not reach the devices.
struct RobotReadings {
  hal::JointState joints;
  hal::Odometry odometry;
};

/// The readings of the last read().
RobotReadings readings_of(const hal::Robot& robot);

/// A pose on the floor (x, y in m, yaw in rad) as a transform of the world frame.
Eigen::Isometry3d planar_pose(double x, double y, double yaw);
/// The base's pose in the world (odometry's frame).
Eigen::Isometry3d world_T_base(const hal::Pose2d& pose);
/// The pose in the world of a frame `base_T_frame` carried by the arm, from the readings
/// (`arm` gives the kinematics, `frame` names the arm's frame the transform starts from).
Eigen::Isometry3d world_T_frame(const RobotReadings& readings, const kinematics::ArmModel& arm,
                                const std::string& frame,
                                const Eigen::Isometry3d& frame_T_target = Eigen::Isometry3d::Identity());

}  // namespace librarian::tasks
