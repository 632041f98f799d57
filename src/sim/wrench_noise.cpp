#include "librarian/sim/wrench_noise.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "librarian/common/error.h"

namespace librarian::sim {
namespace {

void check_error_setting(const char* name, double value) {
  if (!std::isfinite(value) || value < 0.0) {
    throw InputError("wrist sensor: " + std::string(name) + " must be finite and >= 0, got " + std::to_string(value));
  }
}

void check_range_setting(const char* name, double value) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw InputError("wrist sensor: " + std::string(name) + " must be finite and > 0, got " + std::to_string(value));
  }
}

const scene::WristSensorSettings& checked(const scene::WristSensorSettings& s) {
  check_error_setting("force_noise", s.force_noise);
  check_error_setting("torque_noise", s.torque_noise);
  check_error_setting("force_bias", s.force_bias);
  check_error_setting("torque_bias", s.torque_bias);
  check_error_setting("force_drift", s.force_drift);
  check_error_setting("torque_drift", s.torque_drift);
  check_range_setting("force_range", s.force_range);
  check_range_setting("torque_range", s.torque_range);
  return s;
}

// a uniform number in [-1, 1) from the engine's top 53 bits: exact and the same everywhere
double symmetric_unit(std::mt19937_64& engine) { return static_cast<double>(engine() >> 11) * 0x1.0p-52 - 1.0; }

Eigen::Vector3d saturated(const Eigen::Vector3d& value, double range) { return value.cwiseMax(-range).cwiseMin(range); }

}  // namespace

WrenchNoise::WrenchNoise(const scene::WristSensorSettings& settings, std::uint64_t seed)
    : settings_(checked(settings)), engine_(seed) {
  Eigen::Vector3d force, torque;
  for (int i = 0; i < 3; ++i) force[i] = symmetric_unit(engine_);
  for (int i = 0; i < 3; ++i) torque[i] = symmetric_unit(engine_);
  bias_.force = settings_.force_bias * force;
  bias_.torque = settings_.torque_bias * torque;
}

Eigen::Vector3d WrenchNoise::standard_normal3() {
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v[i] = normal_(engine_);
  return v;
}

RawWrench WrenchNoise::apply(const RawWrench& truth, double time) {
  // the same draws on every call, used or not, keep the stream independent of the settings
  const Eigen::Vector3d drift_force = standard_normal3();
  const Eigen::Vector3d drift_torque = standard_normal3();
  const Eigen::Vector3d noise_force = standard_normal3();
  const Eigen::Vector3d noise_torque = standard_normal3();

  double dt = 0.0;
  if (std::isfinite(time)) {
    if (last_time_) dt = std::max(0.0, time - *last_time_);
    if (!last_time_ || time > *last_time_) last_time_ = time;
  }
  if (dt > 0.0) {
    const double root_dt = std::sqrt(dt);
    drift_.force += root_dt * settings_.force_drift * drift_force;
    drift_.torque += root_dt * settings_.torque_drift * drift_torque;
  }

  RawWrench reading;
  reading.force =
      saturated(truth.force + bias_.force + drift_.force + settings_.force_noise * noise_force, settings_.force_range);
  reading.torque = saturated(truth.torque + bias_.torque + drift_.torque + settings_.torque_noise * noise_torque,
                             settings_.torque_range);
  return reading;
}

}  // namespace librarian::sim
