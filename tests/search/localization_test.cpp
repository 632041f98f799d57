#include "librarian/search/localization.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "librarian/common/error.h"
#include "search/small_floor.h"

namespace librarian::search {
namespace {

using ::testing::HasSubstr;

class LocalizationTest : public ::testing::Test {
 protected:
  library::LibraryDescription library_ = testing::small_library();
  OccupancyGrid grid_ = OccupancyGrid::from_floor(testing::small_floor(library_), 0.05);
  // the world the laser sees, finer than the robot's map
  OccupancyGrid world_ = OccupancyGrid::from_floor(testing::small_floor(library_), 0.01);
  LocalizationOptions options_;
};

double error(const hal::Pose2d& a, const hal::Pose2d& b) { return std::hypot(a.x - b.x, a.y - b.y); }

TEST_F(LocalizationTest, AWrongFirstBeliefIsCorrectedByTheScans) {
  const hal::Pose2d truth{3.0, 1.5, 0.3};
  testing::KinematicBase base(world_, truth);
  options_.initial_position_spread = 0.15;
  options_.initial_heading_spread = 0.1;
  Localization localization(grid_, {3.12, 1.42, 0.38}, options_);
  for (int i = 0; i < 40; ++i) {
    // turning on the spot, so that each scan weighs a moved belief
    base.drive({0.0, 0.0, 0.2}, 0.1);
    localization.predict({0.0, 0.0, 0.02});
    localization.update(base.scan(options_.scanner_mount));
  }
  EXPECT_LT(error(localization.estimate(), base.truth), 0.04);
  EXPECT_NEAR(std::remainder(localization.estimate().yaw - base.truth.yaw, 2 * M_PI), 0.0, 0.03);
}

TEST_F(LocalizationTest, StaysOnTheMapWhereTheOdometryDrifts) {
  testing::KinematicBase base(world_, {1.0, 1.5, 0.0}, 11);
  Localization localization(grid_, base.truth, options_);
  hal::Pose2d last_odometry = base.odometry;
  double worst = 0.0;
  // 8 m along the aisle and back at 0.5 m/s, a scan every 0.1 s
  for (int i = 0; i < 320; ++i) {
    base.drive({i < 160 ? 0.5 : -0.5, 0.0, 0.0}, 0.1);
    localization.predict(odometry_increment(last_odometry, base.odometry));
    last_odometry = base.odometry;
    localization.update(base.scan(options_.scanner_mount));
    worst = std::max(worst, error(localization.estimate(), base.truth));
  }
  EXPECT_LT(worst, 0.05);
  EXPECT_LT(localization.spread(), 0.05);
}

TEST_F(LocalizationTest, APersonInTheScanDoesNotPullTheEstimate) {
  testing::KinematicBase base(world_, {4.0, 1.5, 0.0});
  Localization localization(grid_, base.truth, options_);
  const std::vector<testing::Walker> people{{{4.8, 1.2}, {4.8, 1.2}, 0.0, 0.25}, {{3.5, 2.2}, {3.5, 2.2}, 0.0, 0.25}};
  for (int i = 0; i < 30; ++i) {
    base.drive({0.0, 0.0, 0.1}, 0.1);
    localization.predict({0.0, 0.0, 0.01});
    localization.update(base.scan(options_.scanner_mount, people));
  }
  EXPECT_LT(error(localization.estimate(), base.truth), 0.04);
}

TEST_F(LocalizationTest, TheSameSeedGivesTheSameEstimates) {
  testing::KinematicBase base(world_, {3.0, 1.5, 0.0});
  const hal::LaserScan scan = base.scan(options_.scanner_mount);
  Localization a(grid_, {3.05, 1.5, 0.0}, options_), b(grid_, {3.05, 1.5, 0.0}, options_);
  for (Localization* l : {&a, &b}) {
    l->predict({0.1, 0.0, 0.0});
    l->update(scan);
  }
  EXPECT_EQ(a.estimate().x, b.estimate().x);
  EXPECT_EQ(a.estimate().yaw, b.estimate().yaw);
}

TEST_F(LocalizationTest, OptionsOutOfRangeAreNamed) {
  options_.particles = 1;
  EXPECT_THAT([&] { Localization(grid_, {}, options_); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("'particles'")));
}

TEST(OdometryIncrementTest, ComposesBackToTheSecondPose) {
  const hal::Pose2d from{1.0, 2.0, 0.7}, to{1.4, 1.7, -0.2};
  const hal::Pose2d back = compose(from, odometry_increment(from, to));
  EXPECT_NEAR(back.x, to.x, 1e-12);
  EXPECT_NEAR(back.y, to.y, 1e-12);
  EXPECT_NEAR(back.yaw, to.yaw, 1e-12);
}

}  // namespace
}  // namespace librarian::search
