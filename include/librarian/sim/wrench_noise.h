#pragma once
/// @file
/// A seeded error model of the wrist force/torque sensor, for the simulation backend.
///
/// MuJoCo's own sensor `noise` draws from C `rand()`, which is global and not seedable, so
/// the simulated sensor adds its errors here instead (DESIGN.md section 5).

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <random>

#include "librarian/scene/scene_description.h"
#include "librarian/sim/robot_world.h"

namespace librarian::sim {

/// Errors of the simulated wrist sensor: a constant bias drawn once, a random-walk drift and
/// white noise, all from one seed, then saturation at the sensor's range.
///
/// Each axis reads truth + bias + drift(t) + noise, clamped to +-range. The bias is uniform in
/// +-bias per axis; the drift starts at zero at the first reading and advances by
/// sqrt(dt) drift N(0, 1) per reading; the noise is N(0, noise^2), drawn afresh each reading.
/// Every reading draws the same numbers whatever the settings, so results depend only on the
/// seed and the sequence of calls (and changing one setting leaves the other errors as
/// they were).
class WrenchNoise {
 public:
  /// @throws InputError naming the setting when one is negative or not finite, or a range
  /// is not positive.
  WrenchNoise(const scene::WristSensorSettings& settings, std::uint64_t seed);

  /// The reading the sensor reports for the true wrench `truth` at time `time` (s,
  /// non-decreasing; an earlier time counts as no time passed).
  RawWrench apply(const RawWrench& truth, double time);

  const scene::WristSensorSettings& settings() const { return settings_; }
  /// The constant offsets drawn at construction (force, torque).
  const RawWrench& bias() const { return bias_; }
  /// The drift accumulated so far.
  const RawWrench& drift() const { return drift_; }

 private:
  Eigen::Vector3d standard_normal3();

  scene::WristSensorSettings settings_;
  std::mt19937_64 engine_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  RawWrench bias_;
  RawWrench drift_;
  std::optional<double> last_time_;
};

}  // namespace librarian::sim
