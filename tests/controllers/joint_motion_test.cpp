#include "librarian/controllers/joint_motion.h"

#include <gtest/gtest.h>

#include "librarian/common/error.h"
#include "librarian/kinematics/librarian_arm.h"
#include "librarian/sim/sim_backend.h"
#include "support/paths.h"

namespace librarian::controllers {
namespace {

hal::Robot make_robot() {
  sim::SimBackendOptions options;
  options.scene = testing::plain_scene();
  return sim::make_sim_robot(std::make_shared<sim::SimSession>(std::move(options)));
}

TEST(JointMotionTest, MovesTheArmToATargetThroughTheInterfaces) {
  hal::Robot robot = make_robot();
  robot.start();
  Eigen::VectorXd target(7);
  target << 0.3, 0.6, -0.2, 1.0, 0.1, 0.8, -0.3;
  const LoopResult result = move_arm_to(robot, target);
  ASSERT_TRUE(result.ok()) << result.detail;
  robot.read_all(robot.clock->now(), hal::Duration(0.002));
  EXPECT_LT((robot.arm->joint_state().position - target).cwiseAbs().maxCoeff(), 2e-4);
  EXPECT_GT(result.cycles, 100);
  EXPECT_LT(result.duration, 5.0);
}

TEST(JointMotionTest, ThePreviewOfAMoveGoesWhereAndAsLongAsTheMoveItself) {
  hal::Robot robot = make_robot();
  robot.start();
  robot.read_all(robot.clock->now(), hal::Duration(0.002));
  const Eigen::VectorXd start = robot.arm->joint_state().position;
  Eigen::VectorXd target(7);
  target << 0.3, 0.6, -0.2, 1.0, 0.1, 0.8, -0.3;
  const JointMoveOptions options;
  const Eigen::VectorXd& limits = robot.arm->velocity_limits();
  const std::vector<Eigen::VectorXd> path = joint_move_path(start, target, limits, options, 5);
  ASSERT_GE(path.size(), 3u);
  EXPECT_TRUE(path.front().isApprox(start, 0.0));
  EXPECT_LT((path.back() - target).cwiseAbs().maxCoeff(), options.tolerance);
  // no joint faster than its share of its limit
  for (std::size_t i = 1; i + 1 < path.size(); ++i) {
    const Eigen::VectorXd step = (path[i] - path[i - 1]).cwiseAbs();
    EXPECT_TRUE((step.array() <= options.speed_fraction * limits.array() * 5 * options.period + 1e-12).all()) << i;
  }
  // as long as the move on the simulated arm, which follows its commands closely
  const LoopResult moved = move_arm_to(robot, target, options);
  ASSERT_TRUE(moved.ok()) << moved.detail;
  const double previewed = static_cast<double>(path.size() - 1) * 5 * options.period;
  EXPECT_NEAR(previewed, moved.duration, 0.15 * moved.duration);
  EXPECT_THROW(joint_move_path(start, target.head(6), limits), InputError);
}

TEST(JointMotionTest, TimesOutInsteadOfHanging) {
  hal::Robot robot = make_robot();
  robot.start();
  JointMoveOptions options;
  options.timeout = 0.1;
  Eigen::VectorXd far = Eigen::VectorXd::Zero(7);
  far[0] = 2.5;
  const LoopResult result = move_arm_to(robot, far, options);
  EXPECT_EQ(result.outcome, LoopOutcome::timed_out);
  EXPECT_NEAR(result.duration, 0.1, 0.01);
}

TEST(JointMotionTest, LookAtPointsTheOpticalAxisAtTheTarget) {
  const hal::Pose2d base{1.0, 2.0, M_PI / 2};
  const Eigen::Isometry3d pose = look_at_from_base(Eigen::Vector3d(1.0, 3.5, 1.2), 0.5, base);
  // in the base frame the target is 1.5 m straight ahead
  EXPECT_TRUE(pose.translation().isApprox(Eigen::Vector3d(1.0, 0.0, 1.2), 1e-12));
  EXPECT_TRUE(pose.linear().col(2).isApprox(Eigen::Vector3d::UnitX(), 1e-12));
  EXPECT_TRUE(pose.linear().col(1).isApprox(-Eigen::Vector3d::UnitZ(), 1e-12));
  EXPECT_NEAR(pose.linear().determinant(), 1.0, 1e-12);
}

}  // namespace
}  // namespace librarian::controllers
