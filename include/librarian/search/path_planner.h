#pragma once
/// @file
/// Paths for the holonomic base on the occupancy grid: A* over the cells the base's disc
/// fits in, preferring a comfortable clearance, then shortened where a straight line keeps
/// the clearance.

#include <optional>
#include <vector>

#include "librarian/library/library_description.h"
#include "librarian/search/occupancy_grid.h"

namespace librarian::search {

struct PlannerOptions {
  /// m, the base's radius with its margin: cells nearer an obstacle are not entered. The
  /// XR4000 is about 0.6 m across, the arm folded over it. In [0.05, 2].
  double robot_radius = 0.4;
  /// m of clearance beyond which a cell costs only its length: nearer, each metre of path
  /// costs `proximity_cost` more per metre of clearance missing. In [robot_radius, 5].
  double comfortable_clearance = 0.8;
  /// Extra cost a metre of path a metre short of comfort. In [0, 100].
  double proximity_cost = 4.0;
};

/// @throws InputError naming the field out of range.
void check_planner_options(const PlannerOptions& options);

/// A path from its start to its goal, as waypoints (m, world).
struct Path {
  std::vector<library::Point2> waypoints;
  double length() const;
};

/// The path from `start` to `goal`, or nullopt when the base cannot get there (either end too
/// near an obstacle, or no way through). @throws InputError for options out of range.
std::optional<Path> plan_path(const OccupancyGrid& grid, library::Point2 start, library::Point2 goal,
                              const PlannerOptions& options = {});

}  // namespace librarian::search
