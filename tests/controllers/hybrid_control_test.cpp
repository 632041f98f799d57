#include "librarian/controllers/hybrid_control.h"

#include <gtest/gtest.h>

#include <cmath>

#include "librarian/common/error.h"

namespace librarian::controllers {
namespace {

TEST(ScrewTransformTest, MovesATwistBetweenFrames) {
  // b is a's frame turned 90 degrees about z and shifted 1 m along a's x
  Eigen::Isometry3d a_T_b = Eigen::Translation3d(1.0, 0.0, 0.0) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());
  Twist in_b = Twist::Zero();
  in_b[axis::wz] = 1.0;  // spinning about b's z, at b's origin
  const Twist in_a = screw_transform(a_T_b) * in_b;
  // seen at a's origin, 1 m away, the spin also moves it: v = t x w = (1,0,0) x (0,0,1)
  EXPECT_NEAR(in_a[axis::vx], 0.0, 1e-12);
  EXPECT_NEAR(in_a[axis::vy], -1.0, 1e-12);
  EXPECT_NEAR(in_a[axis::wz], 1.0, 1e-12);
  Twist slide = Twist::Zero();
  slide[axis::vx] = 1.0;  // along b's x, which is a's y
  EXPECT_NEAR((screw_transform(a_T_b) * slide)[axis::vy], 1.0, 1e-12);
}

TEST(SelectionMatrixTest, SplitsTheDirections) {
  const SelectionMatrix s = selection_matrix({axis::vx, axis::wz});
  Twist vision = Twist::Constant(1.0), force = Twist::Constant(2.0);
  const Twist t = hybrid_twist(s, vision, force);
  EXPECT_EQ(t[axis::vx], 1.0);
  EXPECT_EQ(t[axis::wz], 1.0);
  EXPECT_EQ(t[axis::vz], 2.0);
  EXPECT_EQ(t[axis::vy], 2.0);
  EXPECT_THROW(selection_matrix({6}), InputError);
}

TEST(VisualServoTest, GivesLambdaZTimesTheErrorAlongX) {
  VisualServoParameters p;
  p.gain = 2.0;
  p.max_speed = 1.0;
  const FeatureTarget target{0.1, 0.4};
  // at the calibration depth s* = 0.1; the feature 0.01 to its right, 0.4 m away
  const Twist t = lateral_visual_servo(0.11, target, 0.4, p);
  EXPECT_NEAR(t[axis::vx], 2.0 * 0.4 * 0.01, 1e-12);
  EXPECT_EQ(t.tail<5>().norm(), 0.0);
  // nearer, the same lateral offset of the point is a larger s*
  EXPECT_NEAR(target.at_depth(0.2), 0.2, 1e-12);
  EXPECT_NEAR(lateral_visual_servo(0.2, target, 0.2, p)[axis::vx], 0.0, 1e-12);
}

TEST(VisualServoTest, ClipsAndRejectsBadInput) {
  VisualServoParameters p;
  p.max_speed = 0.01;
  EXPECT_DOUBLE_EQ(lateral_visual_servo(0.5, {0.0, 0.3}, 0.3, p)[axis::vx], 0.01);
  EXPECT_DOUBLE_EQ(lateral_visual_servo(-0.5, {0.0, 0.3}, 0.3, p)[axis::vx], -0.01);
  EXPECT_THROW(lateral_visual_servo(NAN, {0.0, 0.3}, 0.3, p), InputError);
  EXPECT_THROW(lateral_visual_servo(0.0, {0.0, 0.3}, 0.0, p), InputError);
  p.gain = 0.0;
  EXPECT_THROW(lateral_visual_servo(0.0, {0.0, 0.3}, 0.3, p), InputError);
}

// a point seen by a camera that moves with the law's twist: x = X / Z, dX/dt = -v
TEST(VisualServoTest, TheErrorDecaysExponentially) {
  VisualServoParameters p;
  p.gain = 3.0;
  p.max_speed = 1.0;
  const FeatureTarget target{0.05, 0.3};
  double lateral = 0.03;  // the point's X in the camera frame; it should reach 0.015
  const double depth = 0.3, dt = 0.001;
  const double e0 = lateral / depth - target.x;
  for (int i = 0; i < 500; ++i) lateral -= lateral_visual_servo(lateral / depth, target, depth, p)[axis::vx] * dt;
  const double e = lateral / depth - target.x;
  EXPECT_NEAR(e / e0, std::exp(-3.0 * 0.5), 1e-3);
}

TEST(ForceLawTest, DrivesThePushToTheDesiredForce) {
  const ForceLawParameters p{1.0, 0.02, 0.03};
  EXPECT_NEAR(force_law(0.0, p), 0.02, 1e-12);    // free space: toward the books
  EXPECT_NEAR(force_law(1.0, p), 0.0, 1e-12);     // at f*: still
  EXPECT_NEAR(force_law(2.0, p), -0.02, 1e-12);   // too hard: back off
  EXPECT_NEAR(force_law(-10.0, p), 0.03, 1e-12);  // clipped
}

TEST(RollServoTest, TurnsTheToolToTheBooksLeanAndLeavesAnUprightOneAlone) {
  RollServoParameters p;
  p.gain = 4.0;
  p.max_rate = 1.0;
  const double lean = 0.12;  // about 7 degrees, top to the right
  const Twist t = roll_visual_servo(lean, 0.02, p);
  EXPECT_NEAR(t[axis::wz], 4.0 * (0.12 - 0.02), 1e-12);
  EXPECT_EQ(t.head<5>().norm(), 0.0);
  // the lean is measured in the task frame: integrated, the roll decays as exp(-gain t)
  double roll = 0.0;
  for (int i = 0; i < 250; ++i) roll += 0.002 * roll_visual_servo(lean, roll, p)[axis::wz];
  EXPECT_NEAR(lean - roll, lean * std::exp(-4.0 * 0.5), 2e-3);
  // within the upright band the target is upright: a rolled tool turns back
  EXPECT_EQ(roll_target(0.5 * p.upright_band, p), 0.0);
  EXPECT_LT(roll_visual_servo(0.5 * p.upright_band, 0.05, p)[axis::wz], 0.0);
  EXPECT_EQ(roll_target(-lean, p), -lean);
}

TEST(RollServoTest, ClipsAndRejectsBadInput) {
  RollServoParameters p;
  p.max_rate = 0.1;
  EXPECT_DOUBLE_EQ(roll_visual_servo(1.0, 0.0, p)[axis::wz], 0.1);
  EXPECT_DOUBLE_EQ(roll_visual_servo(-1.0, 0.0, p)[axis::wz], -0.1);
  EXPECT_THROW(roll_visual_servo(NAN, 0.0, p), InputError);
  EXPECT_THROW(roll_visual_servo(0.0, INFINITY, p), InputError);
  p.gain = 0.0;
  EXPECT_THROW(roll_visual_servo(0.0, 0.0, p), InputError);
}

}  // namespace
}  // namespace librarian::controllers
