#include "librarian/sim/robot_world.h"

#include <gtest/gtest.h>

#include "librarian/common/embedded_resources.h"
#include "librarian/common/error.h"
#include "librarian/scene/mjcf_writer.h"
#include "librarian/sim/sim_backend.h"
#include "support/paths.h"

namespace librarian::sim {
namespace {

class RobotWorldTest : public ::testing::Test {
 protected:
  RobotWorldTest() : model_(load_scene_model(testing::plain_scene())), world_(model_) {
    world_.set_start(Eigen::Vector3d::Zero(), start_, 0.02);
  }
  void TearDown() override { EXPECT_EQ(world_.warning_count(), 0); }

  std::shared_ptr<const Model> model_;
  RobotWorld world_;
  Eigen::VectorXd start_ = (Eigen::VectorXd(7) << 0.0, 0.5, 0.0, 1.2, 0.0, 1.0, 0.0).finished();
};

TEST_F(RobotWorldTest, HoldsItsPostureAgainstGravity) {
  for (int i = 0; i < 1000; ++i) world_.advance(0.002);  // 2 s without commands: brakes hold
  EXPECT_LT((world_.arm_position() - start_).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_LT(world_.base_pose().norm(), 1e-6);
  EXPECT_NEAR(world_.time(), 2.0, 1e-9);
}

TEST_F(RobotWorldTest, ArmTracksAVelocityCommand) {
  Eigen::VectorXd velocity = Eigen::VectorXd::Zero(7);
  velocity[0] = 0.2;
  velocity[3] = -0.1;
  for (int i = 0; i < 500; ++i) {  // 1 s at 500 Hz
    world_.command_arm_velocity(velocity);
    world_.advance(0.002);
  }
  const Eigen::VectorXd moved = world_.arm_position() - start_;
  EXPECT_NEAR(moved[0], 0.2, 0.005);
  EXPECT_NEAR(moved[3], -0.1, 0.005);
  EXPECT_NEAR(world_.arm_velocity()[0], 0.2, 0.01);
}

TEST_F(RobotWorldTest, ArmBrakesWhenCommandsStop) {
  Eigen::VectorXd velocity = Eigen::VectorXd::Zero(7);
  velocity[0] = 0.5;
  world_.command_arm_velocity(velocity);
  for (int i = 0; i < 250; ++i) world_.advance(0.002);  // one command, then silence
  // the command expires after 6 ms: the arm moved at most a few milliradians
  EXPECT_LT(world_.arm_position()[0] - start_[0], 0.01);
  EXPECT_LT(std::abs(world_.arm_velocity()[0]), 1e-3);
}

TEST_F(RobotWorldTest, BaseFollowsWorldVelocity) {
  for (int i = 0; i < 500; ++i) {
    world_.command_base_velocity(Eigen::Vector3d(0.2, -0.1, 0.3));
    world_.advance(0.002);
  }
  EXPECT_NEAR(world_.base_pose()[0], 0.2, 0.01);
  EXPECT_NEAR(world_.base_pose()[1], -0.1, 0.01);
  EXPECT_NEAR(world_.base_pose()[2], 0.3, 0.01);
}

TEST_F(RobotWorldTest, GripperMovesToWidthAtSpeed) {
  world_.command_gripper(0.08, 0.1, 20.0);
  world_.advance(0.3);
  EXPECT_NEAR(world_.gripper_width(), 0.05, 0.004);  // 0.02 + 0.1 m/s * 0.3 s, still moving
  world_.advance(1.0);
  EXPECT_NEAR(world_.gripper_width(), 0.08, 1e-3);
}

TEST_F(RobotWorldTest, WristSensorFeelsTheGrippersWeight) {
  // arm pointing the tool straight down: the sensor carries the gripper (0.8 + 2 x 0.08 kg)
  Eigen::VectorXd down = Eigen::VectorXd::Zero(7);
  down[1] = M_PI / 2;
  down[3] = M_PI / 2;
  down[5] = 0.0;
  world_.set_start(Eigen::Vector3d::Zero(), down, 0.02);
  world_.advance(0.5);
  EXPECT_NEAR(world_.wrist_wrench().force.norm(), 0.96 * 9.81, 0.2);
}

TEST_F(RobotWorldTest, CameraOpticalFrameLooksAlongTheFlangeZ) {
  const Eigen::Isometry3d flange = world_.site_pose(model_->id(mjOBJ_SITE, "flange"));
  const Eigen::Isometry3d left = world_.camera_optical_pose(model_->id(mjOBJ_CAMERA, "camera_left"));
  EXPECT_LT((flange.linear().col(2) - left.linear().col(2)).norm(), 1e-9);
  EXPECT_LT((flange.linear().col(1) - left.linear().col(1)).norm(), 1e-9);
}

TEST_F(RobotWorldTest, APoseIsTakenAsItIsWithoutSimulating) {
  const Eigen::VectorXd q = (Eigen::VectorXd(7) << 0.3, 0.4, -0.2, 1.0, 0.1, 0.8, 0.2).finished();
  world_.pose_robot(Eigen::Vector3d(0.1, -0.2, 0.3), q, 0.04);
  EXPECT_TRUE(world_.arm_position().isApprox(q, 1e-12));
  EXPECT_TRUE(world_.base_pose().isApprox(Eigen::Vector3d(0.1, -0.2, 0.3), 1e-12));
  EXPECT_NEAR(world_.gripper_width(), 0.04, 1e-9);
  EXPECT_DOUBLE_EQ(world_.time(), 0.0);
  EXPECT_TRUE(world_.robot_contacts().empty());  // the floor under the base does not count
  EXPECT_THROW(world_.pose_robot(Eigen::Vector3d::Zero(), Eigen::VectorXd::Zero(6), 0.0), InputError);
  EXPECT_THROW(world_.pose_robot(Eigen::Vector3d(std::nan(""), 0.0, 0.0), q, 0.0), InputError);
}

TEST_F(RobotWorldTest, StartOutsideTheLimitsIsRejected) {
  Eigen::VectorXd bad = start_;
  bad[1] = 3.0;
  EXPECT_THROW(world_.set_start(Eigen::Vector3d::Zero(), bad, 0.02), InputError);
  EXPECT_THROW(world_.set_start(Eigen::Vector3d::Zero(), Eigen::VectorXd::Zero(3), 0.02), InputError);
}

}  // namespace
}  // namespace librarian::sim
