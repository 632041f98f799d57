#include "librarian/search/path_planner.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "librarian/common/error.h"
#include "search/small_floor.h"

namespace librarian::search {
namespace {

using ::testing::HasSubstr;

// the least clearance along the path, sampled every centimetre
double least_clearance(const OccupancyGrid& grid, const Path& path) {
  double least = 1e9;
  for (std::size_t i = 1; i < path.waypoints.size(); ++i) {
    const library::Point2 a = path.waypoints[i - 1], b = path.waypoints[i];
    const int steps = std::max(1, static_cast<int>(std::hypot(b.x - a.x, b.y - a.y) / 0.01));
    for (int k = 0; k <= steps; ++k) {
      const double t = static_cast<double>(k) / steps;
      least = std::min(least, grid.clearance(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)));
    }
  }
  return least;
}

class PathPlannerTest : public ::testing::Test {
 protected:
  library::LibraryDescription library_ = testing::small_library();
  OccupancyGrid grid_ = OccupancyGrid::from_floor(testing::small_floor(library_), 0.05);
};

TEST_F(PathPlannerTest, GoesAroundTheBookcasesKeepingClearOfEverything) {
  // from the aisle in front of A to behind B: round the row's east end, past the table
  const auto path = plan_path(grid_, {2.0, 1.5}, {6.0, 4.2});
  ASSERT_TRUE(path.has_value());
  EXPECT_GE(least_clearance(grid_, *path), 0.4);
  EXPECT_GT(path->length(), 6.0);  // the gap between the bookcases is too narrow for the base
  EXPECT_LT(path->length(), 11.0);
  EXPECT_LE(path->waypoints.size(), 8u);  // shortened to a few straight legs
  EXPECT_DOUBLE_EQ(path->waypoints.front().x, 2.0);
  EXPECT_DOUBLE_EQ(path->waypoints.back().y, 4.2);
}

TEST_F(PathPlannerTest, AStraightWayIsOneLeg) {
  const auto path = plan_path(grid_, {2.0, 1.5}, {8.0, 1.5});
  ASSERT_TRUE(path.has_value());
  EXPECT_EQ(path->waypoints.size(), 2u);
  EXPECT_NEAR(path->length(), 6.0, 1e-9);
}

TEST_F(PathPlannerTest, NoPathIntoAnObstacleOrThroughAClosedWay) {
  EXPECT_FALSE(plan_path(grid_, {2.0, 1.5}, {3.0, 3.1}).has_value());  // inside bookcase A
  EXPECT_FALSE(plan_path(grid_, {2.0, 1.5}, {8.2, 5.0}).has_value());  // on the table
  // a wall across the room: the north side cannot be reached
  library::Floor floor = testing::small_floor(library_);
  floor.walls.push_back({{0.0, 2.5}, {10.0, 2.5}, 0.2});
  const OccupancyGrid closed = OccupancyGrid::from_floor(floor, 0.05);
  EXPECT_FALSE(plan_path(closed, {2.0, 1.5}, {5.0, 4.5}).has_value());
}

TEST_F(PathPlannerTest, OptionsOutOfRangeAreNamed) {
  PlannerOptions options;
  options.robot_radius = 0.0;
  EXPECT_THAT(
      [&] {
        plan_path(grid_, {2.0, 1.5}, {8.0, 1.5}, options);
      },
      ::testing::ThrowsMessage<InputError>(HasSubstr("'robot_radius'")));
}

}  // namespace
}  // namespace librarian::search
