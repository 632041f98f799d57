#pragma once
/// @file
/// Where the base is on the library map: Monte Carlo localization, a particle filter moved by
/// the odometry's increments and weighed by how well the laser's returns fall on the map's
/// occupied cells (the likelihood field of the grid's clearance). Seeded: the same seed,
/// odometry and scans give the same estimates.

#include <cstdint>
#include <random>
#include <vector>

#include "librarian/hal/laser_scan.h"
#include "librarian/hal/mobile_base.h"
#include "librarian/search/occupancy_grid.h"

namespace librarian::search {

struct LocalizationOptions {
  int particles = 300;  ///< in [10, 100000]
  /// m and rad, standard deviations of the first belief's spread about the given pose.
  double initial_position_spread = 0.05;
  double initial_heading_spread = 0.03;
  /// Motion noise, as fractions: a metre driven spreads the position by `position_noise` m and
  /// the heading by `heading_noise` rad; a radian turned spreads the heading by `turn_noise`.
  double position_noise = 0.03;
  double heading_noise = 0.02;
  double turn_noise = 0.03;
  /// m, the spread of a return about the nearest occupied cell (the likelihood field's).
  double hit_spread = 0.05;
  /// The probability of a return that the map does not explain (a person, a chair), in [0, 1).
  double unexplained = 0.2;
  int beams = 72;  ///< returns used per scan, evenly chosen, in [1, 4096]
  /// The scanner's pose on the base (m forward, m left, rad).
  hal::Pose2d scanner_mount{0.25, 0.0, 0.0};
  std::uint64_t seed = 1;
};

/// @throws InputError naming the field out of range.
void check_localization_options(const LocalizationOptions& options);

class Localization {
 public:
  /// A belief about `start` with the options' spread. @throws InputError for options out of
  /// range.
  Localization(const OccupancyGrid& map, const hal::Pose2d& start, const LocalizationOptions& options = {});

  /// Moves every particle by an odometry increment: `moved` in the base's frame at the last
  /// pose (m forward, m left, rad turned), with noise in proportion.
  void predict(const hal::Pose2d& moved);
  /// Weighs the particles by `scan` and resamples when few carry the weight.
  void update(const hal::LaserScan& scan);
  /// Refines the estimate by matching every return of `scan` to the map (a coarse-to-fine
  /// search within a few centimetres and degrees of it) and moves the particles with it; for a
  /// base at rest, whose particles no motion spreads. Returns the refined estimate.
  hal::Pose2d refine(const hal::LaserScan& scan);
  /// The weighted mean pose.
  hal::Pose2d estimate() const;
  /// m, the particles' spread about the estimate (root mean square distance).
  double spread() const;

 private:
  struct Particle {
    hal::Pose2d pose;
    double weight = 1.0;
  };
  void resample();
  double log_likelihood(const hal::Pose2d& pose, const hal::LaserScan& scan, std::size_t step) const;

  const OccupancyGrid& map_;
  LocalizationOptions options_;
  std::vector<Particle> particles_;
  std::mt19937_64 random_;
};

/// The odometry increment from `from` to `to` (both odometry poses), in the base's frame at
/// `from`: what Localization::predict takes.
hal::Pose2d odometry_increment(const hal::Pose2d& from, const hal::Pose2d& to);

/// `pose` moved by `increment` (in the base's frame at `pose`).
hal::Pose2d compose(const hal::Pose2d& pose, const hal::Pose2d& increment);

}  // namespace librarian::search
