#include "librarian/hal/command_checks.h"

#include <gtest/gtest.h>

#include <cmath>

namespace librarian::hal {
namespace {

TEST(CommandChecksTest, JointVelocitiesWithinTheirLimitsAreTakenAndNothingElse) {
  const Eigen::VectorXd limits = Eigen::VectorXd::Constant(3, 1.0);
  EXPECT_TRUE(within_velocity_limits(Eigen::Vector3d(1.0, -1.0, 0.0), limits));
  EXPECT_FALSE(within_velocity_limits(Eigen::Vector3d(1.01, 0.0, 0.0), limits));
  EXPECT_FALSE(within_velocity_limits(Eigen::Vector3d(std::nan(""), 0.0, 0.0), limits));
  EXPECT_FALSE(within_velocity_limits(Eigen::Vector3d(INFINITY, 0.0, 0.0), limits));
  EXPECT_FALSE(within_velocity_limits(Eigen::Vector2d(0.0, 0.0), limits));
}

TEST(CommandChecksTest, TwistsAndJawsOutsideTheirRangesOrNotFiniteAreRefused) {
  const Twist2d limits{0.6, 0.6, 1.0};
  EXPECT_TRUE(within_twist_limits({0.6, -0.6, 1.0}, limits));
  EXPECT_FALSE(within_twist_limits({0.61, 0.0, 0.0}, limits));
  EXPECT_FALSE(within_twist_limits({0.0, std::nan(""), 0.0}, limits));
  const GripperLimits jaws{0.1, 0.1, 40.0};
  EXPECT_TRUE(within_gripper_limits({0.05, 0.05, 20.0}, jaws));
  EXPECT_FALSE(within_gripper_limits({0.11, 0.05, 20.0}, jaws));
  EXPECT_FALSE(within_gripper_limits({0.05, 0.0, 20.0}, jaws));
  EXPECT_FALSE(within_gripper_limits({0.05, 0.05, 41.0}, jaws));
  EXPECT_FALSE(within_gripper_limits({std::nan(""), 0.05, 20.0}, jaws));
}

}  // namespace
}  // namespace librarian::hal
