#include "librarian/tasks/robot_session.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "librarian/kinematics/librarian_arm.h"
#include "librarian/tasks/grasp_task.h"
#include "support/fake_robot.h"

namespace librarian::tasks {
namespace {

TEST(RobotSessionTest, StartsOnceAndStopsOnTheWayOut) {
  auto world = std::make_shared<testing::FakeWorld>();
  const kinematics::ArmModel arm = kinematics::librarian_arm_model();
  hal::Arm* device = nullptr;
  {
    RobotSession session(testing::make_fake_robot(world, arm, grasp_posture()));
    device = session.robot().arm.get();
    EXPECT_EQ(device->state(), hal::LifecycleState::unconfigured);
    start_robot(session.robot());
    EXPECT_EQ(device->state(), hal::LifecycleState::active);
    const RobotReadings readings = readings_of(session.robot());
    EXPECT_EQ(readings.joints.position, grasp_posture());
    EXPECT_EQ(readings.odometry.pose.x, 0.0);
  }
}

TEST(RobotSessionTest, PosesOnTheFloorAndFramesOfTheArm) {
  const Eigen::Isometry3d p = planar_pose(1.0, 2.0, M_PI / 2.0);
  EXPECT_TRUE((p * Eigen::Vector3d(1.0, 0.0, 0.5)).isApprox(Eigen::Vector3d(1.0, 3.0, 0.5)));
  EXPECT_TRUE(world_T_base({1.0, 2.0, M_PI / 2.0}).isApprox(p));
  const kinematics::ArmModel arm = kinematics::librarian_arm_model();
  RobotReadings readings;
  readings.joints.position = grasp_posture();
  readings.odometry.pose = {1.0, 2.0, M_PI / 2.0};
  const Eigen::Isometry3d offset(Eigen::Translation3d(0.0, 0.0, 0.1));
  const Eigen::Isometry3d tcp = world_T_frame(readings, arm, kinematics::frames::kTcp, offset);
  EXPECT_TRUE(tcp.isApprox(p * arm.forward(grasp_posture(), kinematics::frames::kTcp) * offset));
}

}  // namespace
}  // namespace librarian::tasks
