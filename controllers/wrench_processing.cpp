#include "librarian/controllers/wrench_processing.h"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <string>

#include "librarian/common/error.h"

namespace librarian::controllers {
namespace {

void check_load(const RigidLoad& load, const std::string& what) {
  if (!(load.mass >= 0.0) || !std::isfinite(load.mass) || !load.center_of_mass.allFinite()) {
    throw InputError("wrench processing: the " + what +
                     " needs a finite, non-negative mass and a finite centre of mass, got " +
                     std::to_string(load.mass) + " kg");
  }
}

WrenchProcessingOptions validated(WrenchProcessingOptions options) {
  check_load(options.tool, "tool");
  if (!options.gravity.allFinite()) throw InputError("wrench processing: the gravity is not finite");
  // the filter checks the period and the cutoff against the Nyquist frequency
  const LowPassFilter check(options.cutoff_frequency, options.sample_period);
  return options;
}

std::array<LowPassFilter, 6> make_filters(const WrenchProcessingOptions& o) {
  const LowPassFilter f(o.cutoff_frequency, o.sample_period);
  return {f, f, f, f, f, f};
}

double sign_of(ReadingConvention convention) { return convention == ReadingConvention::sensor_on_tool ? 1.0 : -1.0; }

}  // namespace

RigidLoad combine(const RigidLoad& a, const RigidLoad& b) {
  const double mass = a.mass + b.mass;
  if (mass <= 0.0) return {0.0, Eigen::Vector3d::Zero()};
  return {mass, (a.mass * a.center_of_mass + b.mass * b.center_of_mass) / mass};
}

RigidLoad librarian_tool_load() {
  // models/librarian_robot.xml, body gripper_base (origin = site ft_frame): the palm's
  // inertial, 0.8 kg at z 0.03; each finger body at z 0.05 with its inertial 0.05 further,
  // 0.08 kg at x -/+(q + 0.002); the fingers move together, so x cancels
  const RigidLoad palm{0.8, Eigen::Vector3d(0.0, 0.0, 0.03)};
  const RigidLoad fingers{2 * 0.08, Eigen::Vector3d(0.0, 0.0, 0.05 + 0.05)};
  return combine(palm, fingers);
}

WrenchProcessor::WrenchProcessor(WrenchProcessingOptions options)
    : options_(validated(std::move(options))), filters_(make_filters(options_)) {}

RigidLoad WrenchProcessor::load() const { return combine(options_.tool, payload_); }

void WrenchProcessor::set_payload(const RigidLoad& payload) {
  check_load(payload, "payload");
  payload_ = payload;
}

void WrenchProcessor::clear_payload() { payload_ = {}; }

hal::Wrench WrenchProcessor::expected_reading(const RigidLoad& load, const Eigen::Matrix3d& base_R_sensor,
                                              const Eigen::Vector3d& acceleration) const {
  // what holds the load up and accelerates it: m (a - g), in the sensor frame; its moment
  // about the sensor origin is c x that force (a point mass: angular terms neglected)
  const Eigen::Vector3d force = load.mass * (base_R_sensor.transpose() * (acceleration - options_.gravity));
  const double sign = sign_of(options_.convention);
  hal::Wrench w;
  w.force = sign * force;
  w.torque = sign * load.center_of_mass.cross(force);
  return w;
}

void WrenchProcessor::tare(const std::vector<hal::Wrench>& samples, const Eigen::Matrix3d& base_R_sensor) {
  if (samples.empty()) throw InputError("wrench processing: tare needs at least one sample");
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
  for (const hal::Wrench& s : samples) {
    force += s.force;
    torque += s.torque;
  }
  const double n = static_cast<double>(samples.size());
  const hal::Wrench expected = expected_reading(load(), base_R_sensor, Eigen::Vector3d::Zero());
  offset_.stamp = samples.back().stamp;
  offset_.force = force / n - expected.force;
  offset_.torque = torque / n - expected.torque;
  tared_ = true;
  reset_filter();
}

void WrenchProcessor::reset_filter() {
  for (LowPassFilter& f : filters_) f.reset(0.0);
  contact_ = {};
}

hal::Wrench WrenchProcessor::update(const hal::Wrench& raw, const Eigen::Isometry3d& base_T_sensor,
                                    const Eigen::Vector3d& acceleration) {
  // a corrupt sample must not poison the filter's state for good: hold the last output
  if (!raw.force.allFinite() || !raw.torque.allFinite() || !base_T_sensor.matrix().allFinite() ||
      !acceleration.allFinite()) {
    contact_.stamp = raw.stamp;
    return contact_;
  }
  const hal::Wrench expected = expected_reading(load(), base_T_sensor.linear(), acceleration);
  // reading = sign (load's support - contact): the contact is what the load alone does not explain
  const double sign = sign_of(options_.convention);
  const Eigen::Vector3d force = sign * (expected.force - (raw.force - offset_.force));
  const Eigen::Vector3d torque = sign * (expected.torque - (raw.torque - offset_.torque));
  contact_.stamp = raw.stamp;
  for (Eigen::Index i = 0; i < 3; ++i) {
    contact_.force[i] = filters_[static_cast<size_t>(i)].update(force[i]);
    contact_.torque[i] = filters_[static_cast<size_t>(i + 3)].update(torque[i]);
  }
  return contact_;
}

RigidLoad estimate_payload(const std::vector<hal::Wrench>& contact_samples,
                           const std::vector<Eigen::Matrix3d>& base_R_sensor, const Eigen::Vector3d& gravity) {
  if (contact_samples.empty() || contact_samples.size() != base_R_sensor.size()) {
    throw InputError("estimate payload: need as many orientations as samples, and at least one; got " +
                     std::to_string(contact_samples.size()) + " samples and " + std::to_string(base_R_sensor.size()) +
                     " orientations");
  }
  if (!(gravity.norm() > 0.0)) throw InputError("estimate payload: the gravity is zero");
  // a held load at rest reads as a contact: its weight m g_s (force) and c x m g_s = -g_s x (m c)
  // (torque), g_s the gravity in the sensor frame: linear in m and in p = m c
  const auto n = static_cast<Eigen::Index>(contact_samples.size());
  double fg = 0.0;
  double gg = 0.0;
  Eigen::MatrixXd a(3 * n, 3);
  Eigen::VectorXd b(3 * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d g = base_R_sensor[static_cast<size_t>(i)].transpose() * gravity;
    const hal::Wrench& w = contact_samples[static_cast<size_t>(i)];
    fg += w.force.dot(g);
    gg += g.squaredNorm();
    // -g x p as a matrix product
    a.block<3, 3>(3 * i, 0) << 0.0, g.z(), -g.y(), -g.z(), 0.0, g.x(), g.y(), -g.x(), 0.0;
    b.segment<3>(3 * i) = w.torque;
  }
  RigidLoad load;
  load.mass = std::max(0.0, fg / gg);  // noise on an empty hold must not give a negative mass
  // minimum-norm least squares: from one orientation the part of p along gravity is unseen
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> solver(a);
  solver.setThreshold(1e-6);
  const Eigen::Vector3d p = solver.solve(b);
  if (load.mass > 1e-9) load.center_of_mass = p / load.mass;
  return load;
}

}  // namespace librarian::controllers
