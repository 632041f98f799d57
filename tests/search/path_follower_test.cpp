#include "librarian/search/path_follower.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "librarian/common/error.h"
#include "librarian/search/localization.h"

namespace librarian::search {
namespace {

using ::testing::HasSubstr;

TEST(PathFollowerTest, ArrivesOnTheGoalWithItsHeadingWithinTheLimits) {
  const Path path{{{0.0, 0.0}, {2.0, 0.0}, {2.0, 1.5}}};
  FollowerOptions options;
  PathFollower follower(path, M_PI / 2.0, options);
  hal::Pose2d pose{0.0, 0.0, 0.0};
  double t = 0.0, last_speed = 0.0, worst_accel = 0.0, farthest = 0.0;
  const double dt = 0.02;
  while (!follower.arrived() && t < 60.0) {
    const hal::Twist2d twist = follower.command(pose, dt);
    EXPECT_LE(std::hypot(twist.vx, twist.vy), options.max_speed + 1e-9);
    EXPECT_LE(std::abs(twist.wz), options.max_turn_rate + 1e-9);
    const double speed = std::hypot(twist.vx, twist.vy);
    worst_accel = std::max(worst_accel, (speed - last_speed) / dt);
    last_speed = speed;
    pose = compose(pose, {twist.vx * dt, twist.vy * dt, twist.wz * dt});
    // the corner is cut by no more than the look-ahead allows
    farthest = std::max(farthest, std::min(std::abs(pose.y), std::abs(pose.x - 2.0)));
    t += dt;
  }
  ASSERT_TRUE(follower.arrived());
  EXPECT_NEAR(pose.x, 2.0, options.position_tolerance);
  EXPECT_NEAR(pose.y, 1.5, options.position_tolerance);
  EXPECT_NEAR(pose.yaw, M_PI / 2.0, options.heading_tolerance);
  EXPECT_LE(worst_accel, options.max_acceleration * 1.01);
  EXPECT_LT(farthest, options.look_ahead);
  EXPECT_LT(t, 15.0);  // 3.5 m at 0.5 m/s, with the ramps and the final approach
  EXPECT_EQ(follower.command(pose, dt).vx, 0.0);
}

TEST(PathFollowerTest, FacesTheWayItDrivesUntilNearTheGoal) {
  // 4 m west, to arrive facing east: on the way it faces west, where its laser looks
  FollowerOptions options;
  PathFollower follower(Path{{{0.0, 0.0}, {-4.0, 0.0}}}, 0.0, options);
  hal::Pose2d pose{0.0, 0.0, 0.0};
  double t = 0.0, yaw_midway = 0.0;
  const double dt = 0.02;
  while (!follower.arrived() && t < 60.0) {
    const hal::Twist2d twist = follower.command(pose, dt);
    pose = compose(pose, {twist.vx * dt, twist.vy * dt, twist.wz * dt});
    if (std::abs(pose.x + 2.5) < 0.02) yaw_midway = pose.yaw;
    t += dt;
  }
  ASSERT_TRUE(follower.arrived());
  EXPECT_NEAR(std::abs(std::remainder(yaw_midway, 2.0 * M_PI)), M_PI, 0.1);
  EXPECT_NEAR(pose.x, -4.0, options.position_tolerance);
  EXPECT_NEAR(std::remainder(pose.yaw, 2.0 * M_PI), 0.0, options.heading_tolerance);
  // 0 keeps the goal's heading all the way
  options.face_travel_beyond = 0.0;
  PathFollower keeping(Path{{{0.0, 0.0}, {-4.0, 0.0}}}, 0.0, options);
  EXPECT_EQ(keeping.command({0.0, 0.0, 0.0}, dt).wz, 0.0);
}

TEST(PathFollowerTest, BrakesAtTheAccelerationLimit) {
  PathFollower follower(Path{{{0.0, 0.0}, {5.0, 0.0}}}, 0.0);
  hal::Pose2d pose;
  for (int i = 0; i < 200; ++i) pose = compose(pose, {follower.command(pose, 0.02).vx * 0.02, 0.0, 0.0});
  const double v0 = follower.command(pose, 0.02).vx;
  EXPECT_NEAR(v0, 0.5, 1e-6);
  EXPECT_NEAR(follower.brake(pose, 0.1).vx, v0 - 0.05, 1e-9);
}

TEST(PathFollowerTest, RefusesAnEmptyPathAndOptionsOutOfRange) {
  EXPECT_THAT([] { PathFollower(Path{}, 0.0); }, ::testing::ThrowsMessage<InputError>(HasSubstr("waypoint")));
  FollowerOptions options;
  options.max_speed = 3.0;
  EXPECT_THAT(
      [&] {
        PathFollower(Path{{{0, 0}, {1, 0}}}, 0.0, options);
      },
      ::testing::ThrowsMessage<InputError>(HasSubstr("'max_speed'")));
}

}  // namespace
}  // namespace librarian::search
