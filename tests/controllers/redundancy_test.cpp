#include "librarian/controllers/redundancy.h"

#include <gtest/gtest.h>

#include "librarian/common/error.h"
#include "librarian/kinematics/librarian_arm.h"

namespace librarian::controllers {
namespace {

Eigen::VectorXd posture() {
  Eigen::VectorXd q(7);
  q << 0.1, 0.4, -0.1, 1.5, 0.2, -0.6, 0.1;
  return q;
}

TEST(ResolveTwistTest, FollowsTheTwistExactly) {
  const kinematics::ArmModel arm = kinematics::librarian_arm_model();
  const Eigen::VectorXd q = posture();
  const kinematics::Jacobian j = arm.jacobian(q, kinematics::frames::kTcp);
  Twist twist;
  twist << 0.02, -0.01, 0.03, 0.1, -0.05, 0.02;
  RedundancyParameters p;
  p.damping = 1e-6;
  const Eigen::VectorXd rest = q + Eigen::VectorXd::Constant(7, 0.3);  // a posture pull that must not disturb the task
  const JointVelocities v = resolve_twist(j, twist, q, rest, arm.limits(), p);
  EXPECT_DOUBLE_EQ(v.scale, 1.0);
  EXPECT_LT((j * v.velocity - twist).norm(), 1e-6);
}

TEST(ResolveTwistTest, UsesTheNullSpaceForThePosture) {
  const kinematics::ArmModel arm = kinematics::librarian_arm_model();
  const Eigen::VectorXd q = posture();
  const kinematics::Jacobian j = arm.jacobian(q, kinematics::frames::kTcp);
  Eigen::VectorXd rest = q;
  rest[2] += 0.5;  // S3 away: reachable by self-motion only
  const JointVelocities v = resolve_twist(j, Twist::Zero(), q, rest, arm.limits());
  EXPECT_GT(v.velocity.norm(), 1e-3);
  EXPECT_LT((j * v.velocity).norm(), 1e-4);
  EXPECT_GT(v.velocity.dot(rest - q), 0.0);
}

TEST(ResolveTwistTest, ScalesIntoTheVelocityLimitsAndKeepsTheDirection) {
  const kinematics::ArmModel arm = kinematics::librarian_arm_model();
  const Eigen::VectorXd q = posture();
  const kinematics::Jacobian j = arm.jacobian(q, kinematics::frames::kTcp);
  Twist fast = Twist::Zero();
  fast[axis::vx] = 5.0;
  const JointVelocities v = resolve_twist(j, fast, q, q, arm.limits());
  EXPECT_LT(v.scale, 1.0);
  for (int i = 0; i < 7; ++i) EXPECT_LE(std::abs(v.velocity[i]), arm.limits()[static_cast<std::size_t>(i)].velocity);
  const Twist done = j * v.velocity;
  EXPECT_GT(done.normalized().dot(fast.normalized()), 0.999);
}

TEST(ResolveTwistTest, PushesAwayFromAJointLimit) {
  const kinematics::ArmModel arm = kinematics::librarian_arm_model();
  Eigen::VectorXd q = posture();
  q[2] = arm.limits()[2].upper - 0.05;  // S3 near its upper limit
  const kinematics::Jacobian j = arm.jacobian(q, kinematics::frames::kTcp);
  const JointVelocities v = resolve_twist(j, Twist::Zero(), q, q, arm.limits());
  EXPECT_LT(v.velocity[2], 0.0);
}

TEST(ResolveTwistTest, RejectsMismatchedSizes) {
  const kinematics::ArmModel arm = kinematics::librarian_arm_model();
  const Eigen::VectorXd q = posture();
  EXPECT_THROW(
      resolve_twist(arm.jacobian(q, kinematics::frames::kTcp), Twist::Zero(), q, Eigen::VectorXd(3), arm.limits()),
      InputError);
}

}  // namespace
}  // namespace librarian::controllers
