#include "librarian/search/navigator.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "librarian/common/error.h"
#include "search/small_floor.h"

namespace librarian::search {
namespace {

using ::testing::HasSubstr;

struct Drive {
  NavigationState state = NavigationState::driving;
  double seconds = 0.0;
  double least_clearance = 1e9;  // of the base's true centre from the map's things
  double nearest_person = 1e9;   // m between the base's centre and a person's
  int stops = 0;                 // cycles blocked
};

// drives the kinematic base with the navigator at 50 Hz, a scan every 0.1 s, for at most `limit` s
Drive drive(Navigator& navigator, testing::KinematicBase& base, const std::vector<testing::Walker>& people,
            const LocalizationOptions& localization, double limit = 120.0) {
  Drive out;
  const double dt = 0.02;
  for (int cycle = 0; base.time < limit; ++cycle) {
    hal::LaserScan scan;
    if (cycle % 5 == 0) scan = base.scan(localization.scanner_mount, people);
    const NavigationStep step = navigator.step(base.odometry, cycle % 5 == 0 ? &scan : nullptr, dt);
    out.state = step.state;
    if (step.state == NavigationState::arrived || step.state == NavigationState::no_path) break;
    out.stops += step.state == NavigationState::blocked ? 1 : 0;
    base.drive(step.command, dt);
    out.least_clearance = std::min(out.least_clearance, base.map_.clearance(base.truth.x, base.truth.y));
    for (const testing::Walker& w : people) {
      const library::Point2 p = w.at(base.time);
      out.nearest_person = std::min(out.nearest_person, std::hypot(p.x - base.truth.x, p.y - base.truth.y));
    }
  }
  out.seconds = base.time;
  return out;
}

class NavigatorTest : public ::testing::Test {
 protected:
  library::LibraryDescription library_ = testing::small_library();
  OccupancyGrid grid_ = OccupancyGrid::from_floor(testing::small_floor(library_), 0.025);
  // the world the laser sees, finer than the robot's map
  OccupancyGrid world_ = OccupancyGrid::from_floor(testing::small_floor(library_), 0.01);
  NavigationOptions options_;
};

TEST_F(NavigatorTest, DrivesFromTheDockToTheStandBeforeAModule) {
  // the dock in the room's south-west corner; B's last module, round the end of the row
  const hal::Pose2d dock{1.0, 0.8, 0.0};
  testing::KinematicBase base(world_, dock);
  Navigator navigator(grid_, dock, base.odometry, options_);
  const hal::Pose2d stand = stand_before_module(testing::small_floor(library_).bookcases[1], 2, 1.25);
  ASSERT_TRUE(navigator.go_to(stand));
  const Drive result = drive(navigator, base, {}, options_.localization);
  ASSERT_EQ(result.state, NavigationState::arrived);
  EXPECT_LT(std::hypot(base.truth.x - stand.x, base.truth.y - stand.y), 0.02);
  EXPECT_LT(std::abs(std::remainder(base.truth.yaw - stand.yaw, 2 * M_PI)), 0.035);
  EXPECT_GE(result.least_clearance, options_.planner.robot_radius - 0.03);
  EXPECT_LT(result.seconds, 40.0);
  // behind the row and back
  const hal::Pose2d behind{5.0, 4.5, M_PI};
  ASSERT_TRUE(navigator.go_to(behind));
  EXPECT_EQ(drive(navigator, base, {}, options_.localization).state, NavigationState::arrived);
  EXPECT_LT(std::hypot(base.truth.x - behind.x, base.truth.y - behind.y), 0.03);
}

TEST_F(NavigatorTest, StopsForAPersonCrossingTheAisleAndGoesOn) {
  const hal::Pose2d start{1.0, 1.5, 0.0};
  testing::KinematicBase base(world_, start);
  Navigator navigator(grid_, start, base.odometry, options_);
  // someone walks across the aisle at x = 4, as the base comes
  const std::vector<testing::Walker> people{{{4.0, 0.3}, {4.0, 2.7}, 0.4, 0.25, 3.0, true}};
  ASSERT_TRUE(navigator.go_to({8.0, 1.5, 0.0}));
  const Drive result = drive(navigator, base, people, options_.localization);
  ASSERT_EQ(result.state, NavigationState::arrived);
  EXPECT_GT(result.stops, 0);
  EXPECT_GT(result.nearest_person, options_.planner.robot_radius + 0.25);  // never touched
  EXPECT_LT(std::hypot(base.truth.x - 8.0, base.truth.y - 1.5), 0.03);
}

TEST_F(NavigatorTest, PlansAroundSomeoneWhoStaysInTheWay) {
  const hal::Pose2d start{1.0, 1.5, 0.0};
  testing::KinematicBase base(world_, start);
  Navigator navigator(grid_, start, base.odometry, options_);
  const std::vector<testing::Walker> people{{{4.0, 1.5}, {4.0, 1.5}, 0.0, 0.25}};  // standing still
  ASSERT_TRUE(navigator.go_to({8.0, 1.5, 0.0}));
  const Drive result = drive(navigator, base, people, options_.localization);
  ASSERT_EQ(result.state, NavigationState::arrived);
  EXPECT_GE(navigator.replans(), 1);
  EXPECT_GT(result.nearest_person, options_.planner.robot_radius + 0.25);
}

TEST_F(NavigatorTest, SomeoneStandingAtArmsLengthBesideTheBaseDoesNotHoldIt) {
  // someone has stepped up beside the base, 0.6 m from its centre, and stays: the base may
  // drive off along the aisle, away from them
  const hal::Pose2d start{3.0, 1.5, 0.0};
  testing::KinematicBase base(world_, start);
  Navigator navigator(grid_, start, base.odometry, options_);
  const std::vector<testing::Walker> people{{{3.0, 2.1}, {3.0, 2.1}, 0.0, 0.2}};
  ASSERT_TRUE(navigator.go_to({7.0, 1.5, 0.0}));
  const Drive result = drive(navigator, base, people, options_.localization, 60.0);
  ASSERT_EQ(result.state, NavigationState::arrived);
  EXPECT_LT(std::hypot(base.truth.x - 7.0, base.truth.y - 1.5), 0.03);
  EXPECT_GE(result.nearest_person, 0.59);  // it drove away, never nearer
}

TEST_F(NavigatorTest, NoPathIsAState) {
  const hal::Pose2d start{1.0, 1.5, 0.0};
  Navigator navigator(grid_, start, start, options_);
  EXPECT_FALSE(navigator.go_to({3.0, 3.1, 0.0}));
  EXPECT_EQ(navigator.state(), NavigationState::no_path);
  EXPECT_EQ(navigator.step(start, nullptr, 0.02).state, NavigationState::no_path);
}

TEST_F(NavigatorTest, OptionsOutOfRangeAreNamed) {
  options_.stop_distance = 0.0;
  EXPECT_THAT([&] { Navigator(grid_, {}, {}, options_); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("'stop_distance'")));
}

}  // namespace
}  // namespace librarian::search
