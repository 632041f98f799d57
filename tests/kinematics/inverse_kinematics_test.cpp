#include "librarian/kinematics/inverse_kinematics.h"

#include <gtest/gtest.h>

#include <random>

#include "librarian/common/units.h"
#include "librarian/kinematics/librarian_arm.h"

namespace librarian::kinematics {
namespace {

Eigen::VectorXd random_q(const ArmModel& arm, std::mt19937_64& rng, double margin) {
  Eigen::VectorXd q(arm.dof());
  for (int i = 0; i < arm.dof(); ++i) {
    const JointLimits& l = arm.limits()[i];
    q[i] = std::uniform_real_distribution<double>(l.lower + margin, l.upper - margin)(rng);
  }
  return q;
}

TEST(InverseKinematicsTest, ReachesHundredRandomReachablePoses) {
  const ArmModel arm = librarian_arm_model();
  std::mt19937_64 rng(2026);
  const Eigen::VectorXd start = arm.clamp_to_limits(Eigen::VectorXd::Zero(7));
  int reached = 0;
  for (int trial = 0; trial < 100; ++trial) {
    // a pose the arm can reach: forward kinematics of a random configuration
    const Eigen::Isometry3d target = arm.forward(random_q(arm, rng, 0.05), frames::kTcp);
    IkOptions options;
    options.seed = static_cast<std::uint64_t>(trial);
    const IkResult result = solve_ik(arm, target, frames::kTcp, start, options);
    ASSERT_TRUE(arm.within_limits(result.q)) << "trial " << trial;
    const Eigen::Matrix<double, 6, 1> error = pose_error(target, arm.forward(result.q, frames::kTcp));
    EXPECT_LT(error.head<3>().norm(), 1e-3) << "trial " << trial;
    EXPECT_LT(error.tail<3>().norm(), 0.01) << "trial " << trial;
    reached += result.converged ? 1 : 0;
  }
  EXPECT_EQ(reached, 100);
}

TEST(InverseKinematicsTest, IsDeterministicForASeed) {
  const ArmModel arm = librarian_arm_model();
  std::mt19937_64 rng(5);
  const Eigen::Isometry3d target = arm.forward(random_q(arm, rng, 0.1), frames::kCamera);
  const IkResult a = solve_ik(arm, target, frames::kCamera, Eigen::VectorXd::Zero(7));
  const IkResult b = solve_ik(arm, target, frames::kCamera, Eigen::VectorXd::Zero(7));
  EXPECT_EQ(a.q, b.q);
  EXPECT_EQ(a.iterations, b.iterations);
}

TEST(InverseKinematicsTest, UnreachablePoseIsReportedNotFaked) {
  const ArmModel arm = librarian_arm_model();
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(3.0, 0.0, 1.0);
  IkOptions options;
  options.restarts = 2;
  const IkResult result = solve_ik(arm, far, frames::kTcp, Eigen::VectorXd::Zero(7), options);
  EXPECT_FALSE(result.converged);
  EXPECT_GT(result.position_error, 1.0);
  EXPECT_TRUE(arm.within_limits(result.q));
}

// the mount height lets the camera see labels from the bottom shelf (0.15 m) to the top of a
// 2 m bookcase (1.95 m) at the 0.45 m working distance, the base standing 0.8-1.3 m from the
// shelf front; low and high labels are seen with the camera pitched (docs/robot.md has the
// reach envelope: level views from 0.49 m up)
TEST(InverseKinematicsTest, CameraSeesFromBottomShelfToTopOfTwoMetreBookcase) {
  const ArmModel arm = librarian_arm_model();
  Eigen::Matrix3d level;
  level << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // x right (-y), y down (-z), z forward (+x)
  for (double height = 0.15; height <= 1.95 + 1e-9; height += 0.1) {
    bool reachable = false;
    for (double pitch_deg = 0; pitch_deg <= 45 + 1e-9 && !reachable; pitch_deg += 5) {
      for (double sign : {1.0, -1.0}) {
        // positive pitch looks down: rotate about the camera's x axis
        const Eigen::Matrix3d rotation =
            level * Eigen::AngleAxisd(units::radians(-sign * pitch_deg), Eigen::Vector3d::UnitX());
        for (double standoff = 0.8; standoff <= 1.3 + 1e-9 && !reachable; standoff += 0.1) {
          Eigen::Isometry3d view = Eigen::Isometry3d::Identity();
          view.linear() = rotation;
          const Eigen::Vector3d label(standoff, 0.0, height);
          view.translation() = label - 0.45 * rotation.col(2);
          reachable = solve_ik(arm, view, frames::kCamera, Eigen::VectorXd::Zero(7)).converged;
        }
      }
    }
    EXPECT_TRUE(reachable) << "the camera cannot see a label at z = " << height << " m";
  }
}

}  // namespace
}  // namespace librarian::kinematics
