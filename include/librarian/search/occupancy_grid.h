#pragma once
/// @file
/// The floor as the base's planner and localization see it: a grid of cells, occupied where
/// the library map has a wall, a bookcase or an obstacle, with each cell's clearance (the
/// distance to the nearest occupied cell).

#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "librarian/hal/mobile_base.h"
#include "librarian/library/library_description.h"

namespace librarian::search {

/// A cell of the grid: row (y) and column (x).
struct Cell {
  int row = 0;
  int col = 0;
  bool operator==(const Cell&) const = default;
};

class OccupancyGrid {
 public:
  /// The floor's walls, bookcases and obstacles rasterised at `resolution` (m a cell, in
  /// [0.01, 0.5]), over their bounds and `margin` m around them; outside the map is occupied.
  /// @throws InputError for a resolution out of range or a floor with nothing on it.
  static OccupancyGrid from_floor(const library::Floor& floor, double resolution = 0.025, double margin = 0.5);

  double resolution() const { return resolution_; }
  int rows() const { return occupied_.rows; }
  int cols() const { return occupied_.cols; }
  /// The cell holding (x, y); it may lie outside the grid (see inside()).
  Cell cell_of(double x, double y) const;
  library::Point2 centre_of(const Cell& cell) const;
  bool inside(const Cell& cell) const;
  bool occupied(const Cell& cell) const;
  /// m from the cell's centre to the nearest occupied cell's edge; 0 for an occupied cell and
  /// outside the grid.
  double clearance(const Cell& cell) const;
  double clearance(double x, double y) const { return clearance(cell_of(x, y)); }
  /// m from (x, y) to the nearest edge between free and occupied cells, negative inside
  /// occupied ones, interpolated between the four nearest cells' centres; nullopt off the grid.
  std::optional<double> signed_distance(double x, double y) const;
  /// m along the ray from (x, y) at `bearing` (rad, world) to the first occupied cell, at most
  /// `max_range`.
  double cast_ray(double x, double y, double bearing, double max_range) const;

  /// A copy with discs of `radius` m occupied at `points` (things the laser sees that the map
  /// does not have), its clearance recomputed.
  OccupancyGrid with_obstacles(const std::vector<library::Point2>& points, double radius) const;

  /// The occupied cells as an image (255 occupied), rows along y: for plots and tests.
  const cv::Mat& occupancy() const { return occupied_; }

 private:
  OccupancyGrid(double resolution, library::Point2 origin, cv::Mat occupied);
  void compute_clearance();

  double resolution_ = 0.05;
  library::Point2 origin_;   // world position of the grid's corner (cell (0, 0)'s lower left)
  cv::Mat occupied_;         // CV_8U, 255 occupied
  cv::Mat clearance_;        // CV_32F, m
  cv::Mat signed_distance_;  // CV_32F, m, negative inside
};

/// A point of `bookcase`'s frame (x along it, y into it from its front edge, m) on the map.
library::Point2 on_map(const library::Bookcase& bookcase, double x, double y);
/// A point of the map in `bookcase`'s frame: x along it, y into it from its front edge (m).
library::Point2 in_bookcase(const library::Bookcase& bookcase, library::Point2 map_point);
/// rad, the heading on the map of a base that faces `bookcase`'s books.
double facing(const library::Bookcase& bookcase);

/// The corners of a bookcase's footprint on the floor, in the world (counter-clockwise).
std::vector<library::Point2> bookcase_footprint(const library::Bookcase& bookcase);

/// Where the base stands to work at `module` of `bookcase`: `distance` m in front of the
/// module's middle, facing the books. @throws InputError for a module the bookcase lacks.
hal::Pose2d stand_before_module(const library::Bookcase& bookcase, int module, double distance);

}  // namespace librarian::search
