#include "librarian/search/occupancy_grid.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "librarian/common/error.h"
#include "search/small_floor.h"

namespace librarian::search {
namespace {

using ::testing::HasSubstr;

TEST(OccupancyGridTest, WallsBookcasesAndObstaclesAreOccupied) {
  const auto library = testing::small_library();
  const OccupancyGrid grid = OccupancyGrid::from_floor(testing::small_floor(library), 0.05);
  EXPECT_TRUE(grid.occupied(grid.cell_of(5.0, 0.0)));   // the south wall
  EXPECT_TRUE(grid.occupied(grid.cell_of(3.0, 3.15)));  // in bookcase A
  EXPECT_TRUE(grid.occupied(grid.cell_of(8.0, 5.0)));   // the table
  EXPECT_FALSE(grid.occupied(grid.cell_of(3.0, 2.0)));  // the aisle
  EXPECT_TRUE(grid.occupied(grid.cell_of(-5.0, 2.0)));  // off the map
  // the aisle's middle is a metre from the wall and from the books
  EXPECT_NEAR(grid.clearance(3.0, 1.5), 1.4, 0.06);
  EXPECT_NEAR(grid.clearance(3.0, 2.5), 0.5, 0.06);
}

TEST(OccupancyGridTest, ARayStopsAtTheFirstOccupiedCell) {
  const auto library = testing::small_library();
  const OccupancyGrid grid = OccupancyGrid::from_floor(testing::small_floor(library), 0.02);
  EXPECT_NEAR(grid.cast_ray(3.0, 1.0, M_PI / 2.0, 8.0), 2.0, 0.03);   // north to A's front
  EXPECT_NEAR(grid.cast_ray(3.0, 1.0, -M_PI / 2.0, 8.0), 0.9, 0.03);  // south to the wall's face
  EXPECT_DOUBLE_EQ(grid.cast_ray(3.0, 1.0, 0.0, 1.5), 1.5);           // nothing within range east
}

TEST(OccupancyGridTest, ObstaclesSeenByTheLaserCanBeAdded) {
  const auto library = testing::small_library();
  const OccupancyGrid grid = OccupancyGrid::from_floor(testing::small_floor(library), 0.05);
  const OccupancyGrid seen = grid.with_obstacles({{5.0, 1.5}}, 0.3);
  EXPECT_TRUE(seen.occupied(seen.cell_of(5.0, 1.5)));
  EXPECT_FALSE(grid.occupied(grid.cell_of(5.0, 1.5)));
  EXPECT_LT(seen.clearance(5.0, 2.0), 0.3);
}

TEST(OccupancyGridTest, TheStandFacesTheModuleAtTheDistance) {
  const auto library = testing::small_library();
  const library::Bookcase& a = testing::small_floor(library).bookcases.front();
  const hal::Pose2d stand = stand_before_module(a, 1, 1.25);
  EXPECT_NEAR(stand.x, 3.0, 1e-9);  // module 1 is the middle one
  EXPECT_NEAR(stand.y, 1.75, 1e-9);
  EXPECT_NEAR(stand.yaw, M_PI / 2.0, 1e-9);
  EXPECT_LT(stand_before_module(a, 0, 1.25).x, 2.2);
  EXPECT_THAT([&] { stand_before_module(a, 3, 1.25); }, ::testing::ThrowsMessage<InputError>(HasSubstr("no module 3")));
}

TEST(OccupancyGridTest, BadResolutionsAndEmptyFloorsAreRefused) {
  const auto library = testing::small_library();
  EXPECT_THAT([&] { OccupancyGrid::from_floor(testing::small_floor(library), 0.0); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("resolution")));
  EXPECT_THAT([&] { OccupancyGrid::from_floor(library::Floor{}, 0.05); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("no walls")));
}

}  // namespace
}  // namespace librarian::search
