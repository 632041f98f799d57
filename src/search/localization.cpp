#include "librarian/search/localization.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "librarian/common/error.h"

namespace librarian::search {

void check_localization_options(const LocalizationOptions& o) {
  const auto check = [](bool ok, const char* field, const char* range) {
    if (!ok) throw InputError(fmt::format("localization option '{}' out of range: must be in {}", field, range));
  };
  check(o.particles >= 10 && o.particles <= 100000, "particles", "[10, 100000]");
  check(o.initial_position_spread >= 0 && o.initial_position_spread <= 10, "initial_position_spread", "[0, 10] m");
  check(o.initial_heading_spread >= 0 && o.initial_heading_spread <= M_PI, "initial_heading_spread", "[0, pi] rad");
  check(o.position_noise >= 0 && o.position_noise <= 1, "position_noise", "[0, 1]");
  check(o.heading_noise >= 0 && o.heading_noise <= 1, "heading_noise", "[0, 1]");
  check(o.turn_noise >= 0 && o.turn_noise <= 1, "turn_noise", "[0, 1]");
  check(o.hit_spread > 0 && o.hit_spread <= 1, "hit_spread", "(0, 1] m");
  check(o.unexplained >= 0 && o.unexplained < 1, "unexplained", "[0, 1)");
  check(o.beams >= 1 && o.beams <= 4096, "beams", "[1, 4096]");
}

hal::Pose2d odometry_increment(const hal::Pose2d& from, const hal::Pose2d& to) {
  const double c = std::cos(from.yaw), s = std::sin(from.yaw), dx = to.x - from.x, dy = to.y - from.y;
  return {c * dx + s * dy, -s * dx + c * dy, std::remainder(to.yaw - from.yaw, 2.0 * M_PI)};
}

hal::Pose2d compose(const hal::Pose2d& pose, const hal::Pose2d& increment) {
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  return {pose.x + c * increment.x - s * increment.y, pose.y + s * increment.x + c * increment.y,
          std::remainder(pose.yaw + increment.yaw, 2.0 * M_PI)};
}

Localization::Localization(const OccupancyGrid& map, const hal::Pose2d& start, const LocalizationOptions& options)
    : map_(map), options_(options), random_(options.seed) {
  check_localization_options(options);
  std::normal_distribution<double> position(0.0, options.initial_position_spread);
  std::normal_distribution<double> heading(0.0, options.initial_heading_spread);
  particles_.resize(static_cast<std::size_t>(options.particles));
  for (Particle& p : particles_) {
    p.pose = {start.x + position(random_), start.y + position(random_), start.yaw + heading(random_)};
    p.weight = 1.0 / options.particles;
  }
}

void Localization::predict(const hal::Pose2d& moved) {
  const double travelled = std::hypot(moved.x, moved.y), turned = std::abs(moved.yaw);
  std::normal_distribution<double> unit(0.0, 1.0);
  const double position_sigma = options_.position_noise * travelled;
  const double heading_sigma = options_.heading_noise * travelled + options_.turn_noise * turned;
  for (Particle& p : particles_) {
    const hal::Pose2d noisy{moved.x + position_sigma * unit(random_), moved.y + position_sigma * unit(random_),
                            moved.yaw + heading_sigma * unit(random_)};
    p.pose = compose(p.pose, noisy);
  }
}

double Localization::log_likelihood(const hal::Pose2d& pose, const hal::LaserScan& scan, std::size_t step) const {
  const hal::Pose2d sensor = compose(pose, options_.scanner_mount);
  const double spread2 = 2.0 * options_.hit_spread * options_.hit_spread;
  const double floor = options_.unexplained / scan.range_max;
  double sum = 0.0;
  for (std::size_t i = 0; i < scan.ranges.size(); i += step) {
    if (!scan.valid(i)) continue;
    const double bearing = sensor.yaw + scan.bearing(i);
    const double x = sensor.x + scan.ranges[i] * std::cos(bearing), y = sensor.y + scan.ranges[i] * std::sin(bearing);
    // a return beyond the map is unexplained; one on the map is likelier the nearer it falls to a wall
    const std::optional<double> off = map_.signed_distance(x, y);
    const double hit = off ? std::exp(-(*off * *off) / spread2) : 0.0;
    sum += std::log((1.0 - options_.unexplained) * hit + floor);
  }
  return sum;
}

void Localization::update(const hal::LaserScan& scan) {
  if (scan.ranges.empty()) return;
  const std::size_t step = std::max<std::size_t>(1, scan.ranges.size() / static_cast<std::size_t>(options_.beams));
  std::vector<double> log_weights(particles_.size());
  for (std::size_t k = 0; k < particles_.size(); ++k) {
    log_weights[k] = std::log(particles_[k].weight) + log_likelihood(particles_[k].pose, scan, step);
  }
  const double top = *std::max_element(log_weights.begin(), log_weights.end());
  double total = 0.0;
  for (std::size_t k = 0; k < particles_.size(); ++k) total += particles_[k].weight = std::exp(log_weights[k] - top);
  double squares = 0.0;
  for (Particle& p : particles_) {
    p.weight /= total;
    squares += p.weight * p.weight;
  }
  if (1.0 / squares < 0.5 * static_cast<double>(particles_.size())) resample();
}

hal::Pose2d Localization::refine(const hal::LaserScan& scan) {
  const hal::Pose2d start = estimate();
  hal::Pose2d best = start;
  double best_score = log_likelihood(best, scan, 1);
  // three rounds, each a 5 x 5 x 5 search around the best so far, a third as wide as the last
  double position_step = 0.02, heading_step = 0.01;
  for (int round = 0; round < 3; ++round, position_step /= 3.0, heading_step /= 3.0) {
    const hal::Pose2d centre = best;
    for (int i = -2; i <= 2; ++i) {
      for (int j = -2; j <= 2; ++j) {
        for (int k = -2; k <= 2; ++k) {
          const hal::Pose2d candidate{centre.x + i * position_step, centre.y + j * position_step,
                                      centre.yaw + k * heading_step};
          const double score = log_likelihood(candidate, scan, 1);
          if (score > best_score) best_score = score, best = candidate;
        }
      }
    }
  }
  const hal::Pose2d shift = odometry_increment(start, best);
  for (Particle& p : particles_) p.pose = compose(p.pose, shift);
  return estimate();
}

void Localization::resample() {
  // low-variance resampling: one random offset, evenly spaced pointers into the weights
  std::uniform_real_distribution<double> offset(0.0, 1.0 / static_cast<double>(particles_.size()));
  std::vector<Particle> drawn;
  drawn.reserve(particles_.size());
  const double n = static_cast<double>(particles_.size());
  double pointer = offset(random_), cumulative = particles_.front().weight;
  std::size_t k = 0;
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    while (pointer > cumulative && k + 1 < particles_.size()) cumulative += particles_[++k].weight;
    drawn.push_back({particles_[k].pose, 1.0 / n});
    pointer += 1.0 / n;
  }
  particles_ = std::move(drawn);
}

hal::Pose2d Localization::estimate() const {
  double x = 0.0, y = 0.0, c = 0.0, s = 0.0;
  for (const Particle& p : particles_) {
    x += p.weight * p.pose.x;
    y += p.weight * p.pose.y;
    c += p.weight * std::cos(p.pose.yaw);
    s += p.weight * std::sin(p.pose.yaw);
  }
  return {x, y, std::atan2(s, c)};
}

double Localization::spread() const {
  const hal::Pose2d mean = estimate();
  double squares = 0.0;
  for (const Particle& p : particles_)
    squares += p.weight * (std::pow(p.pose.x - mean.x, 2) + std::pow(p.pose.y - mean.y, 2));
  return std::sqrt(squares);
}

}  // namespace librarian::search
