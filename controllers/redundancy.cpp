#include "librarian/controllers/redundancy.h"

#include <Eigen/Dense>
#include <algorithm>

#include "librarian/common/error.h"

namespace librarian::controllers {
namespace {

// grows from 0 at `margin` inside a limit to `gain` at the limit, pointing away from it
double limit_repulsion(double q, const kinematics::JointLimits& limit, const RedundancyParameters& p) {
  const double below = q - limit.lower;
  const double above = limit.upper - q;
  if (below < p.limit_margin) return p.limit_gain * (1.0 - std::max(below, 0.0) / p.limit_margin);
  if (above < p.limit_margin) return -p.limit_gain * (1.0 - std::max(above, 0.0) / p.limit_margin);
  return 0.0;
}

}  // namespace

JointVelocities resolve_twist(const kinematics::Jacobian& jacobian, const Twist& twist, const Eigen::VectorXd& q,
                              const Eigen::VectorXd& posture, const std::vector<kinematics::JointLimits>& limits,
                              const RedundancyParameters& parameters) {
  const Eigen::Index n = jacobian.cols();
  if (q.size() != n || posture.size() != n || static_cast<Eigen::Index>(limits.size()) != n) {
    throw InputError("resolve_twist: the Jacobian has " + std::to_string(n) +
                     " columns but q, the posture or the limits have another size");
  }
  // damping grows near a singularity (Chiaverini's adaptive damping on the smallest singular
  // value), so a wrist passing through W1 = 0 slows the motion a little instead of asking
  // the joints for speeds the loop would have to scale everything down for
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(jacobian);
  const double smallest = svd.singularValues()(svd.singularValues().size() - 1);
  double damping = parameters.damping;
  if (smallest < parameters.singular_threshold) {
    const double closeness =
        1.0 - (smallest / parameters.singular_threshold) * (smallest / parameters.singular_threshold);
    damping = std::sqrt(damping * damping + closeness * parameters.singular_damping * parameters.singular_damping);
  }
  const Eigen::Matrix<double, 6, 6> jjt =
      jacobian * jacobian.transpose() + damping * damping * Eigen::Matrix<double, 6, 6>::Identity();
  const Eigen::MatrixXd pseudo_inverse =
      jacobian.transpose() * jjt.ldlt().solve(Eigen::Matrix<double, 6, 6>::Identity());
  Eigen::VectorXd secondary = parameters.posture_gain * (posture - q);
  for (Eigen::Index i = 0; i < n; ++i)
    secondary[i] += limit_repulsion(q[i], limits[static_cast<std::size_t>(i)], parameters);
  const Eigen::MatrixXd null_space = Eigen::MatrixXd::Identity(n, n) - pseudo_inverse * jacobian;

  JointVelocities result;
  result.velocity = pseudo_inverse * twist + null_space * secondary;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double limit = limits[static_cast<std::size_t>(i)].velocity;
    const double magnitude = std::abs(result.velocity[i]);
    if (magnitude > limit && magnitude > 0.0) result.scale = std::min(result.scale, limit / magnitude);
  }
  // a little under the limit: the arm rejects, it does not clip, a command beyond it
  if (result.scale < 1.0) result.velocity *= result.scale * (1.0 - 1e-9);
  return result;
}

}  // namespace librarian::controllers
