#include "librarian/search/occupancy_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "librarian/common/error.h"

namespace librarian::search {
namespace {

// every point the floor's things reach, for the grid's bounds
std::vector<library::Point2> outline_points(const library::Floor& floor) {
  std::vector<library::Point2> points;
  for (const library::Wall& wall : floor.walls) {
    points.push_back(wall.from);
    points.push_back(wall.to);
  }
  for (const library::Bookcase& bookcase : floor.bookcases) {
    for (const library::Point2& corner : bookcase_footprint(bookcase)) points.push_back(corner);
  }
  for (const library::Obstacle& obstacle : floor.obstacles) {
    points.insert(points.end(), obstacle.polygon.begin(), obstacle.polygon.end());
  }
  return points;
}

std::vector<library::Point2> wall_outline(const library::Wall& wall) {
  const double dx = wall.to.x - wall.from.x, dy = wall.to.y - wall.from.y;
  const double length = std::hypot(dx, dy);
  const double h = wall.thickness / 2.0;
  const double nx = length > 0 ? -dy / length * h : h, ny = length > 0 ? dx / length * h : 0.0;
  const double ex = length > 0 ? dx / length * h : 0.0, ey = length > 0 ? dy / length * h : 0.0;
  return {{wall.from.x - ex + nx, wall.from.y - ey + ny},
          {wall.from.x - ex - nx, wall.from.y - ey - ny},
          {wall.to.x + ex - nx, wall.to.y + ey - ny},
          {wall.to.x + ex + nx, wall.to.y + ey + ny}};
}

// occupies the cells whose centres lie inside `polygon` (or on its edge): the grid is not a
// cell larger on one side than on the other, as a rasteriser's outline would make it
void fill_polygon(cv::Mat& occupied, library::Point2 origin, double resolution,
                  const std::vector<library::Point2>& polygon) {
  std::vector<cv::Point2f> contour;
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const library::Point2& p : polygon) {
    const double u = (p.x - origin.x) / resolution - 0.5, v = (p.y - origin.y) / resolution - 0.5;
    contour.emplace_back(static_cast<float>(u), static_cast<float>(v));
    x0 = std::min(x0, u), y0 = std::min(y0, v), x1 = std::max(x1, u), y1 = std::max(y1, v);
  }
  const int c0 = std::max(0, static_cast<int>(std::ceil(x0))), c1 = std::min(occupied.cols - 1, static_cast<int>(x1));
  const int r0 = std::max(0, static_cast<int>(std::ceil(y0))), r1 = std::min(occupied.rows - 1, static_cast<int>(y1));
  for (int r = r0; r <= r1; ++r) {
    for (int c = c0; c <= c1; ++c) {
      if (cv::pointPolygonTest(contour, cv::Point2f(static_cast<float>(c), static_cast<float>(r)), false) >= 0) {
        occupied.at<std::uint8_t>(r, c) = 255;
      }
    }
  }
}

}  // namespace

library::Point2 on_map(const library::Bookcase& bookcase, double x, double y) {
  const library::MapPose& pose = bookcase.pose;
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  return {pose.x + c * x - s * y, pose.y + s * x + c * y};
}

library::Point2 in_bookcase(const library::Bookcase& bookcase, library::Point2 map_point) {
  const library::MapPose& pose = bookcase.pose;
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  const double dx = map_point.x - pose.x, dy = map_point.y - pose.y;
  return {c * dx + s * dy, -s * dx + c * dy};
}

// the books' normal points out of the bookcase, -y in its frame: the base faces +y
double facing(const library::Bookcase& bookcase) { return std::remainder(bookcase.pose.yaw + M_PI / 2.0, 2.0 * M_PI); }

std::vector<library::Point2> bookcase_footprint(const library::Bookcase& bookcase) {
  const double half = bookcase.width() / 2.0;
  return {on_map(bookcase, -half, 0.0), on_map(bookcase, half, 0.0), on_map(bookcase, half, bookcase.depth),
          on_map(bookcase, -half, bookcase.depth)};
}

hal::Pose2d stand_before_module(const library::Bookcase& bookcase, int module, double distance) {
  if (module < 0 || module >= bookcase.modules) {
    throw InputError(fmt::format("bookcase '{}' has no module {} (it has {})", bookcase.id, module, bookcase.modules));
  }
  const double along = bookcase.module_left(module) + bookcase.module_width / 2.0;
  const library::Point2 at = on_map(bookcase, along, -distance);
  return {at.x, at.y, facing(bookcase)};
}

OccupancyGrid::OccupancyGrid(double resolution, library::Point2 origin, cv::Mat occupied)
    : resolution_(resolution), origin_(origin), occupied_(std::move(occupied)) {
  compute_clearance();
}

OccupancyGrid OccupancyGrid::from_floor(const library::Floor& floor, double resolution, double margin) {
  if (!(resolution >= 0.01 && resolution <= 0.5)) {
    throw InputError(fmt::format("grid resolution {} m out of range: must be in [0.01, 0.5]", resolution));
  }
  const std::vector<library::Point2> points = outline_points(floor);
  if (points.empty()) throw InputError(fmt::format("floor '{}' has no walls, bookcases or obstacles to map", floor.id));
  double x0 = std::numeric_limits<double>::max(), y0 = x0, x1 = -x0, y1 = -x0;
  for (const library::Point2& p : points) {
    x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
  }
  const library::Point2 origin{x0 - margin, y0 - margin};
  const int cols = static_cast<int>(std::ceil((x1 - x0 + 2 * margin) / resolution));
  const int rows = static_cast<int>(std::ceil((y1 - y0 + 2 * margin) / resolution));
  cv::Mat occupied(rows, cols, CV_8U, cv::Scalar(0));
  const auto fill = [&](const std::vector<library::Point2>& polygon) {
    fill_polygon(occupied, origin, resolution, polygon);
  };
  for (const library::Wall& wall : floor.walls) fill(wall_outline(wall));
  for (const library::Bookcase& bookcase : floor.bookcases) fill(bookcase_footprint(bookcase));
  for (const library::Obstacle& obstacle : floor.obstacles) fill(obstacle.polygon);
  // the grid's border stands for everything beyond the map
  cv::rectangle(occupied, cv::Rect(0, 0, cols, rows), cv::Scalar(255), 1);
  return OccupancyGrid(resolution, origin, std::move(occupied));
}

void OccupancyGrid::compute_clearance() {
  cv::Mat free = occupied_ == 0;
  cv::distanceTransform(free, clearance_, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  // from a free cell's centre to the nearest occupied cell's edge, half a cell nearer than to its centre
  clearance_ = cv::max(clearance_ * resolution_ - resolution_ / 2.0, 0.0);
  // inside, the distance to the nearest free cell's edge, negative: returns that fall inside
  // a wall count as far off as those that fall short of it
  cv::Mat depth;
  cv::distanceTransform(occupied_, depth, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  cv::Mat inside = cv::max(depth * resolution_ - resolution_ / 2.0, 0.0);
  signed_distance_ = clearance_ - inside;
}

Cell OccupancyGrid::cell_of(double x, double y) const {
  return {static_cast<int>(std::floor((y - origin_.y) / resolution_)),
          static_cast<int>(std::floor((x - origin_.x) / resolution_))};
}

library::Point2 OccupancyGrid::centre_of(const Cell& cell) const {
  return {origin_.x + (cell.col + 0.5) * resolution_, origin_.y + (cell.row + 0.5) * resolution_};
}

bool OccupancyGrid::inside(const Cell& cell) const {
  return cell.row >= 0 && cell.col >= 0 && cell.row < rows() && cell.col < cols();
}

bool OccupancyGrid::occupied(const Cell& cell) const {
  return !inside(cell) || occupied_.at<std::uint8_t>(cell.row, cell.col) != 0;
}

double OccupancyGrid::clearance(const Cell& cell) const {
  return inside(cell) ? clearance_.at<float>(cell.row, cell.col) : 0.0;
}

std::optional<double> OccupancyGrid::signed_distance(double x, double y) const {
  const double u = (x - origin_.x) / resolution_ - 0.5, v = (y - origin_.y) / resolution_ - 0.5;
  const int c = static_cast<int>(std::floor(u)), r = static_cast<int>(std::floor(v));
  if (r < 0 || c < 0 || r + 1 >= rows() || c + 1 >= cols()) return std::nullopt;
  const double fu = u - c, fv = v - r;
  const auto at = [this](int row, int col) { return static_cast<double>(signed_distance_.at<float>(row, col)); };
  return (1 - fv) * ((1 - fu) * at(r, c) + fu * at(r, c + 1)) + fv * ((1 - fu) * at(r + 1, c) + fu * at(r + 1, c + 1));
}

double OccupancyGrid::cast_ray(double x, double y, double bearing, double max_range) const {
  // steps of half a cell: exact enough for a scan model at the grid's resolution
  const double step = resolution_ / 2.0, dx = std::cos(bearing), dy = std::sin(bearing);
  for (double r = 0.0; r < max_range; r += step) {
    if (occupied(cell_of(x + r * dx, y + r * dy))) return r;
  }
  return max_range;
}

OccupancyGrid OccupancyGrid::with_obstacles(const std::vector<library::Point2>& points, double radius) const {
  cv::Mat occupied = occupied_.clone();
  const int cells = std::max(1, static_cast<int>(std::lround(radius / resolution_)));
  for (const library::Point2& p : points) {
    const Cell c = cell_of(p.x, p.y);
    cv::circle(occupied, cv::Point(c.col, c.row), cells, cv::Scalar(255), cv::FILLED);
  }
  return OccupancyGrid(resolution_, origin_, std::move(occupied));
}

}  // namespace librarian::search
