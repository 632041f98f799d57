#include "librarian/tasks/camera_motion.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>

#include "librarian/kinematics/librarian_arm.h"
#include "librarian/tasks/grasp_task.h"
#include "librarian/tasks/robot_session.h"
#include "support/fake_robot.h"

namespace librarian::tasks {
namespace {

TEST(CameraMotionTest, TheFrameArrivesWhereAskedOrTheMoveSaysWhyNot) {
  auto world = std::make_shared<testing::FakeWorld>();
  const kinematics::ArmModel arm = kinematics::librarian_arm_model();
  RobotSession session(testing::make_fake_robot(world, arm, grasp_posture()));
  start_robot(session.robot());
  hal::Robot& robot = session.robot();
  const std::string camera = kinematics::frames::kCamera;
  // 3 cm to the side of where the camera is
  const Eigen::Isometry3d start = arm.forward(robot.arm->joint_state().position, camera);
  const Eigen::Isometry3d goal = Eigen::Translation3d(0.0, 0.03, 0.0) * start;
  const MoveResult move = move_frame_to(robot, arm, goal, camera);
  ASSERT_TRUE(move.ok) << move.why;
  const Eigen::Isometry3d reached = arm.forward(robot.arm->joint_state().position, camera);
  EXPECT_LT((reached.translation() - goal.translation()).norm(), 1e-3);
  // 5 m away: out of reach, and nothing moved
  const Eigen::VectorXd before = robot.arm->joint_state().position;
  const MoveResult far = move_frame_to(robot, arm, Eigen::Translation3d(5.0, 0.0, 0.0) * start, camera);
  EXPECT_FALSE(far.ok);
  EXPECT_THAT(far.why, ::testing::HasSubstr("IK did not reach the view"));
  EXPECT_EQ(robot.arm->joint_state().position, before);
}

}  // namespace
}  // namespace librarian::tasks
