#include "librarian/kinematics/arm_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "librarian/common/error.h"
#include "librarian/common/units.h"
#include "librarian/kinematics/librarian_arm.h"
#include "support/paths.h"

namespace librarian::kinematics {
namespace {

constexpr double kDeg = units::kRadiansPerDegree;

TEST(ArmModelTest, ReadsThePa10ChainAndItsLimits) {
  const ArmModel arm = librarian_arm_model();
  ASSERT_EQ(arm.dof(), 7);
  EXPECT_EQ(arm.joint_names(), (std::vector<std::string>{"S1", "S2", "S3", "E1", "E2", "W1", "W2"}));
  const double expected_degrees[7] = {177, 94, 174, 137, 255, 165, 255};
  for (int i = 0; i < 7; ++i) {
    EXPECT_NEAR(arm.limits()[i].upper, expected_degrees[i] * kDeg, 1e-4) << arm.joint_names()[i];
    EXPECT_NEAR(arm.limits()[i].lower, -expected_degrees[i] * kDeg, 1e-4);
    EXPECT_GT(arm.limits()[i].velocity, 0.0);
    EXPECT_GT(arm.limits()[i].effort, 0.0);
  }
  for (const char* frame : {frames::kTcp, frames::kCamera, frames::kLeftOptical, frames::kRightOptical,
                            frames::kWristSensor, frames::kFlange, frames::kArmBase}) {
    EXPECT_TRUE(arm.has_frame(frame)) << frame;
  }
}

TEST(ArmModelTest, ZeroPostureStandsStraightUp) {
  const ArmModel arm = librarian_arm_model();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(7);
  // mount 0.6 + pedestal 0.1 + 0.215 + upper arm 0.45 + forearm 0.5 + wrist 0.08 + sensor 0.03 + tcp 0.17
  EXPECT_TRUE(arm.forward(zero, frames::kTcp).translation().isApprox(Eigen::Vector3d(0.12, 0.0, 2.145), 1e-12));
  EXPECT_TRUE(arm.forward(zero, frames::kCamera).translation().isApprox(Eigen::Vector3d(0.12, -0.1, 2.005), 1e-12));
  const Eigen::Isometry3d left = arm.forward(zero, frames::kLeftOptical);
  const Eigen::Isometry3d right = arm.forward(zero, frames::kRightOptical);
  EXPECT_NEAR((right.translation() - left.translation()).norm(), 0.090, 1e-12);
}

TEST(ArmModelTest, JacobianMatchesFiniteDifferences) {
  const ArmModel arm = librarian_arm_model();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(-1.5, 1.5);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q(7);
    for (int i = 0; i < 7; ++i) q[i] = angle(rng);
    for (const char* frame : {frames::kTcp, frames::kCamera}) {
      const Jacobian jac = arm.jacobian(q, frame);
      const double h = 1e-7;
      for (int i = 0; i < 7; ++i) {
        Eigen::VectorXd plus = q, minus = q;
        plus[i] += h;
        minus[i] -= h;
        const Eigen::Isometry3d a = arm.forward(plus, frame), b = arm.forward(minus, frame);
        const Eigen::Vector3d linear = (a.translation() - b.translation()) / (2 * h);
        const Eigen::AngleAxisd turn(a.linear() * b.linear().transpose());
        const Eigen::Vector3d angular = turn.angle() * turn.axis() / (2 * h);
        EXPECT_LT((jac.block<3, 1>(0, i) - linear).norm(), 1e-6);
        EXPECT_LT((jac.block<3, 1>(3, i) - angular).norm(), 1e-6);
      }
    }
  }
}

TEST(ArmModelTest, FixedTransformOfTheCameraOnTheTool) {
  const ArmModel arm = librarian_arm_model();
  const Eigen::Isometry3d tcp_T_camera = arm.fixed_transform(frames::kTcp, frames::kCamera);
  EXPECT_TRUE(tcp_T_camera.translation().isApprox(Eigen::Vector3d(0.0, -0.1, -0.14), 1e-12));
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(7, 0.3);
  const Eigen::Isometry3d composed = arm.forward(q, frames::kTcp) * tcp_T_camera;
  EXPECT_TRUE(composed.isApprox(arm.forward(q, frames::kCamera), 1e-12));
  EXPECT_THROW(arm.fixed_transform(frames::kArmBase, frames::kTcp), InputError);
}

TEST(ArmModelTest, LimitsAreCheckedAndClamped) {
  const ArmModel arm = librarian_arm_model();
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  EXPECT_TRUE(arm.within_limits(q));
  q[1] = 2.0;  // S2 stops at 94 degrees
  EXPECT_FALSE(arm.within_limits(q));
  EXPECT_NEAR(arm.clamp_to_limits(q)[1], 94 * kDeg, 1e-4);
}

TEST(ArmModelTest, BadInputIsAClearError) {
  const ArmModel arm = librarian_arm_model();
  EXPECT_THROW(arm.forward(Eigen::VectorXd::Zero(6), frames::kTcp), InputError);
  EXPECT_THROW(arm.forward(Eigen::VectorXd::Zero(7), "no_such_frame"), InputError);
  EXPECT_THROW(ArmModel::from_urdf_string("<robot name='x'><link", "a", "b"), InputError);
  EXPECT_THROW(ArmModel::from_urdf_file("/nonexistent.urdf", "a", "b"), InputError);
  EXPECT_THROW(ArmModel::from_urdf_file(testing::source_dir() / "models/pa10.urdf", "base_link", "no_tip"), InputError);
  try {
    ArmModel::from_urdf_file(testing::source_dir() / "models/pa10.urdf", "tcp", "base_link");
    FAIL() << "a tip above the base must be rejected";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("is not below"));
  }
}

}  // namespace
}  // namespace librarian::kinematics
