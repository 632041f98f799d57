#include "librarian/sim/odometry_errors.h"

#include <cmath>
#include <string>

#include "librarian/common/error.h"

namespace librarian::sim {
namespace {

void check_setting(const char* name, double value) {
  if (!(std::isfinite(value) && value >= 0.0))
    throw InputError(std::string("robot.odometry.") + name + ": must be a finite number, at least 0");
}

double wrapped(double angle) { return std::remainder(angle, 2.0 * M_PI); }

}  // namespace

OdometryModel::OdometryModel(const scene::OdometryErrors& errors, std::uint64_t seed) : errors_(errors), engine_(seed) {
  check_setting("scale", errors.scale);
  check_setting("position_walk", errors.position_walk);
  check_setting("yaw_walk", errors.yaw_walk);
  for (int axis = 0; axis < 3; ++axis) scale_[axis] = 1.0 + errors.scale * normal_(engine_);
}

void OdometryModel::reset(const Eigen::Vector3d& truth, const Eigen::Vector3d& believed) {
  truth_ = truth;
  believed_ = believed;
}

Eigen::Vector3d OdometryModel::read(const Eigen::Vector3d& truth) {
  // the true motion since the last read, in the base's axes where it started
  const double c = std::cos(truth_[2]), s = std::sin(truth_[2]);
  const double dx = truth[0] - truth_[0], dy = truth[1] - truth_[1];
  const Eigen::Vector3d motion(c * dx + s * dy, -s * dx + c * dy, wrapped(truth[2] - truth_[2]));
  const double distance = std::hypot(motion[0], motion[1]);
  const double walk_x = normal_(engine_), walk_y = normal_(engine_), walk_yaw = normal_(engine_);
  Eigen::Vector3d measured = scale_.cwiseProduct(motion);
  measured[0] += errors_.position_walk * std::sqrt(distance) * walk_x;
  measured[1] += errors_.position_walk * std::sqrt(distance) * walk_y;
  measured[2] += errors_.yaw_walk * std::sqrt(distance + std::abs(motion[2])) * walk_yaw;
  // the same motion from where the odometry believes the base stands
  const double bc = std::cos(believed_[2]), bs = std::sin(believed_[2]);
  believed_ += Eigen::Vector3d(bc * measured[0] - bs * measured[1], bs * measured[0] + bc * measured[1], measured[2]);
  believed_[2] = wrapped(believed_[2]);
  truth_ = truth;
  return believed_;
}

Eigen::Vector3d OdometryModel::twist(const Eigen::Vector3d& true_twist) const {
  return scale_.cwiseProduct(true_twist);
}

}  // namespace librarian::sim
