#include "librarian/controllers/hybrid_control.h"

#include <algorithm>
#include <cmath>

#include "librarian/common/error.h"

namespace librarian::controllers {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

}  // namespace

Eigen::Matrix<double, 6, 6> screw_transform(const Eigen::Isometry3d& a_T_b) {
  // v_a = R v_b + t x (R w_b), w_a = R w_b
  const Eigen::Matrix3d r = a_T_b.linear();
  Eigen::Matrix<double, 6, 6> t = Eigen::Matrix<double, 6, 6>::Zero();
  t.topLeftCorner<3, 3>() = r;
  t.topRightCorner<3, 3>() = skew(a_T_b.translation()) * r;
  t.bottomRightCorner<3, 3>() = r;
  return t;
}

SelectionMatrix selection_matrix(std::initializer_list<int> vision_axes) {
  SelectionMatrix s = SelectionMatrix::Zero();
  for (int a : vision_axes) {
    if (a < 0 || a > 5) throw InputError("selection matrix: axis " + std::to_string(a) + " is not one of 0-5");
    s(a, a) = 1.0;
  }
  return s;
}

Twist hybrid_twist(const SelectionMatrix& selection, const Twist& vision, const Twist& force) {
  return selection * vision + (SelectionMatrix::Identity() - selection) * force;
}

Twist lateral_visual_servo(double feature, const FeatureTarget& target, double depth,
                           const VisualServoParameters& parameters) {
  if (!std::isfinite(feature)) throw InputError("visual servo: the feature is not finite");
  if (!(depth > 0.0) || !(target.depth > 0.0)) throw InputError("visual servo: depths must be positive");
  if (!(parameters.gain > 0.0) || !(parameters.max_speed > 0.0)) {
    throw InputError("visual servo: gain and max_speed must be positive");
  }
  const double error = feature - target.at_depth(depth);
  Twist twist = Twist::Zero();
  twist[axis::vx] = std::clamp(parameters.gain * depth * error, -parameters.max_speed, parameters.max_speed);
  return twist;
}

double roll_target(double lean, const RollServoParameters& parameters) {
  return std::abs(lean) < parameters.upright_band ? 0.0 : lean;
}

Twist roll_visual_servo(double lean, double roll, const RollServoParameters& parameters) {
  if (!std::isfinite(lean) || !std::isfinite(roll))
    throw InputError("roll servo: the lean and the roll must be finite");
  if (!(parameters.gain > 0.0) || !(parameters.max_rate > 0.0) || !(parameters.upright_band >= 0.0)) {
    throw InputError("roll servo: gain and max_rate must be positive, upright_band not negative");
  }
  Twist twist = Twist::Zero();
  twist[axis::wz] =
      std::clamp(parameters.gain * (roll_target(lean, parameters) - roll), -parameters.max_rate, parameters.max_rate);
  return twist;
}

double force_law(double pushing_force, const ForceLawParameters& parameters) {
  const double v = parameters.gain * (parameters.desired_force - pushing_force);
  return std::clamp(v, -parameters.max_speed, parameters.max_speed);
}

}  // namespace librarian::controllers
