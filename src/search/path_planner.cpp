#include "librarian/search/path_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include <fmt/format.h>

#include "librarian/common/error.h"

namespace librarian::search {

void check_planner_options(const PlannerOptions& options) {
  if (!(options.robot_radius >= 0.05 && options.robot_radius <= 2.0)) {
    throw InputError(
        fmt::format("planner option 'robot_radius' {} m out of range: must be in [0.05, 2]", options.robot_radius));
  }
  if (!(options.comfortable_clearance >= options.robot_radius && options.comfortable_clearance <= 5.0)) {
    throw InputError(
        fmt::format("planner option 'comfortable_clearance' {} m out of range: must be in [robot_radius, 5]",
                    options.comfortable_clearance));
  }
  if (!(options.proximity_cost >= 0.0 && options.proximity_cost <= 100.0)) {
    throw InputError(
        fmt::format("planner option 'proximity_cost' {} out of range: must be in [0, 100]", options.proximity_cost));
  }
}

double Path::length() const {
  double total = 0.0;
  for (std::size_t i = 1; i < waypoints.size(); ++i) {
    total += std::hypot(waypoints[i].x - waypoints[i - 1].x, waypoints[i].y - waypoints[i - 1].y);
  }
  return total;
}

namespace {

// the A* search over the cells the base fits in; the cells from start to goal, or none
std::vector<Cell> search_cells(const OccupancyGrid& grid, Cell start, Cell goal, const PlannerOptions& options) {
  const int cols = grid.cols();
  const auto index = [cols](const Cell& c) { return static_cast<std::size_t>(c.row) * cols + c.col; };
  const std::size_t cells = static_cast<std::size_t>(grid.rows()) * cols;
  std::vector<double> cost(cells, std::numeric_limits<double>::infinity());
  std::vector<std::int64_t> parent(cells, -1);
  const double res = grid.resolution();
  const auto heuristic = [&](const Cell& c) { return res * std::hypot(c.row - goal.row, c.col - goal.col); };
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  cost[index(start)] = 0.0;
  open.push({heuristic(start), index(start)});
  while (!open.empty()) {
    const auto [priority, at] = open.top();
    open.pop();
    const Cell c{static_cast<int>(at / cols), static_cast<int>(at % cols)};
    if (priority - heuristic(c) > cost[at] + 1e-9) continue;  // a stale entry
    if (c == goal) break;
    for (int dr = -1; dr <= 1; ++dr) {
      for (int dc = -1; dc <= 1; ++dc) {
        const Cell n{c.row + dr, c.col + dc};
        if ((dr == 0 && dc == 0) || !grid.inside(n)) continue;
        const double clearance = grid.clearance(n);
        if (clearance < options.robot_radius) continue;
        const double step = res * std::hypot(dr, dc);
        const double short_of_comfort = std::max(0.0, options.comfortable_clearance - clearance);
        const double through = cost[at] + step * (1.0 + options.proximity_cost * short_of_comfort);
        if (through < cost[index(n)]) {
          cost[index(n)] = through;
          parent[index(n)] = static_cast<std::int64_t>(at);
          open.push({through + heuristic(n), index(n)});
        }
      }
    }
  }
  if (parent[index(goal)] < 0 && !(start == goal)) return {};
  std::vector<Cell> path;
  for (std::int64_t at = static_cast<std::int64_t>(index(goal)); at >= 0; at = parent[static_cast<std::size_t>(at)]) {
    path.push_back({static_cast<int>(at / cols), static_cast<int>(at % cols)});
    if (path.back() == start) break;
  }
  return {path.rbegin(), path.rend()};
}

// whether the straight line keeps the clearance the cells along it had
bool line_clear(const OccupancyGrid& grid, library::Point2 a, library::Point2 b, double needed) {
  const double length = std::hypot(b.x - a.x, b.y - a.y);
  const int steps = std::max(1, static_cast<int>(std::ceil(length / (grid.resolution() / 2.0))));
  for (int i = 0; i <= steps; ++i) {
    const double t = static_cast<double>(i) / steps;
    if (grid.clearance(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)) < needed) return false;
  }
  return true;
}

// drops waypoints a straight line can skip keeping the clearance the cells it replaces had
// (up to the comfortable clearance): straight through a narrow passage, wide of open corners
std::vector<library::Point2> shorten(const OccupancyGrid& grid, const std::vector<library::Point2>& points,
                                     const PlannerOptions& options) {
  std::vector<double> clearance;
  for (const library::Point2& p : points)
    clearance.push_back(std::min(options.comfortable_clearance, grid.clearance(p.x, p.y)));
  std::vector<library::Point2> kept{points.front()};
  std::size_t from = 0;
  while (from + 1 < points.size()) {
    std::size_t to = from + 1;
    for (std::size_t j = points.size() - 1; j > from + 1; --j) {
      const double had =
          *std::min_element(clearance.begin() + static_cast<long>(from), clearance.begin() + static_cast<long>(j) + 1);
      if (line_clear(grid, points[from], points[j], std::max(had - grid.resolution() / 2.0, options.robot_radius))) {
        to = j;
        break;
      }
    }
    kept.push_back(points[to]);
    from = to;
  }
  return kept;
}

}  // namespace

std::optional<Path> plan_path(const OccupancyGrid& grid, library::Point2 start, library::Point2 goal,
                              const PlannerOptions& options) {
  check_planner_options(options);
  const Cell from = grid.cell_of(start.x, start.y), to = grid.cell_of(goal.x, goal.y);
  if (grid.clearance(from) < options.robot_radius || grid.clearance(to) < options.robot_radius) return std::nullopt;
  const std::vector<Cell> cells = search_cells(grid, from, to, options);
  if (cells.empty()) return std::nullopt;
  std::vector<library::Point2> points{start};
  for (std::size_t i = 1; i + 1 < cells.size(); ++i) points.push_back(grid.centre_of(cells[i]));
  points.push_back(goal);
  return Path{shorten(grid, points, options)};
}

}  // namespace librarian::search
