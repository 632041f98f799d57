#pragma once
// A small library floor for the navigation's tests, and a kinematic base to drive on it: the
// true pose follows the commands exactly, the odometry errs by a scale and a random walk, and
// the laser's ranges are cast on the map and on people walking there.

#include <cmath>
#include <random>
#include <vector>

#include "librarian/hal/laser_scan.h"
#include "librarian/library/library_description.h"
#include "librarian/search/localization.h"
#include "librarian/search/occupancy_grid.h"

namespace librarian::search::testing {

// a 10 m x 6 m room, a row of two bookcases facing south across an aisle, a table
inline library::LibraryDescription small_library() {
  return library::load_library_string(R"(name: small
buildings:
  - id: main
    floors:
      - id: ground
        walls:
          - {from: [0, 0], to: [10, 0]}
          - {from: [10, 0], to: [10, 6]}
          - {from: [10, 6], to: [0, 6]}
          - {from: [0, 6], to: [0, 0]}
        obstacles:
          - {name: table, polygon: [[7.5, 4.5], [9.0, 4.5], [9.0, 5.5], [7.5, 5.5]]}
        bookcases:
          - {id: A, pose: [3.0, 3.0, 0]}
          - {id: B, pose: [6.2, 3.0, 0]}
)",
                                      "small.yaml");
}

inline const library::Floor& small_floor(const library::LibraryDescription& library) {
  return library.buildings.front().floors.front();
}

/// A person: a disc walking to and fro between two points from `start` s (or once, and then
/// staying there).
struct Walker {
  library::Point2 from, to;
  double speed = 0.8;    // m/s
  double radius = 0.25;  // m
  double start = 0.0;    // s
  bool once = false;
  library::Point2 at(double t) const {
    const double length = std::hypot(to.x - from.x, to.y - from.y);
    if (length == 0.0) return from;
    const double walked = speed * std::max(0.0, t - start);
    if (once && walked >= length) return to;
    const double s = std::fmod(walked, 2.0 * length);
    const double u = (s < length ? s : 2.0 * length - s) / length;
    return {from.x + u * (to.x - from.x), from.y + u * (to.y - from.y)};
  }
};

class KinematicBase {
 public:
  KinematicBase(const OccupancyGrid& map, hal::Pose2d start, unsigned seed = 7)
      : map_(map), truth(start), odometry(start), random_(seed) {
    std::normal_distribution<double> scale(0.0, 0.01);
    for (double& s : scale_) s = 1.0 + scale(random_);
  }

  /// Drives the commanded twist (base frame) for `period` s.
  void drive(const hal::Twist2d& twist, double period) {
    const hal::Pose2d moved{twist.vx * period, twist.vy * period, twist.wz * period};
    truth = compose(truth, moved);
    std::normal_distribution<double> walk(0.0, 1.0);
    const double travelled = std::hypot(moved.x, moved.y);
    odometry = compose(odometry, {moved.x * scale_[0] + 0.003 * std::sqrt(travelled) * walk(random_),
                                  moved.y * scale_[1] + 0.003 * std::sqrt(travelled) * walk(random_),
                                  moved.yaw * scale_[2] + 0.005 * std::sqrt(travelled) * walk(random_)});
    time += period;
  }

  /// A 270-degree scan from the scanner at `mount`, 1-degree steps, 1 cm of noise.
  hal::LaserScan scan(const hal::Pose2d& mount, const std::vector<Walker>& walkers = {}) {
    hal::LaserScan scan;
    scan.angle_min = -0.75 * M_PI;
    scan.angle_increment = M_PI / 180.0;
    scan.range_max = 8.0;
    const hal::Pose2d sensor = compose(truth, mount);
    std::normal_distribution<double> noise(0.0, 0.01);
    for (int i = 0; i <= 270; ++i) {
      const double bearing = sensor.yaw + scan.bearing(static_cast<std::size_t>(i));
      double range = map_.cast_ray(sensor.x, sensor.y, bearing, scan.range_max);
      for (const Walker& w : walkers) range = std::min(range, ray_to_disc(sensor, bearing, w.at(time), w.radius));
      scan.ranges.push_back(range < scan.range_max ? range + noise(random_) : scan.range_max);
    }
    return scan;
  }

  const OccupancyGrid& map_;
  hal::Pose2d truth, odometry;
  double time = 0.0;

 private:
  static double ray_to_disc(const hal::Pose2d& from, double bearing, library::Point2 centre, double radius) {
    const double dx = std::cos(bearing), dy = std::sin(bearing);
    const double cx = centre.x - from.x, cy = centre.y - from.y;
    const double along = cx * dx + cy * dy, aside2 = cx * cx + cy * cy - along * along;
    if (along <= 0 || aside2 > radius * radius) return 1e9;
    return along - std::sqrt(radius * radius - aside2);
  }
  std::mt19937 random_;
  double scale_[3] = {1, 1, 1};
};

}  // namespace librarian::search::testing
