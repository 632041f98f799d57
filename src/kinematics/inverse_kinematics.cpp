#include "librarian/kinematics/inverse_kinematics.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "librarian/common/error.h"

namespace librarian::kinematics {
namespace {

Eigen::VectorXd mid_range_posture(const ArmModel& model) {
  Eigen::VectorXd posture(model.dof());
  for (int i = 0; i < model.dof(); ++i) {
    const JointLimits& l = model.limits()[static_cast<size_t>(i)];
    posture[i] = (std::isfinite(l.lower) && std::isfinite(l.upper)) ? 0.5 * (l.lower + l.upper) : 0.0;
  }
  return posture;
}

Eigen::VectorXd random_configuration(const ArmModel& model, std::mt19937_64& rng) {
  Eigen::VectorXd q(model.dof());
  for (int i = 0; i < model.dof(); ++i) {
    const JointLimits& l = model.limits()[static_cast<size_t>(i)];
    const double lower = std::isfinite(l.lower) ? l.lower : -M_PI;
    const double upper = std::isfinite(l.upper) ? l.upper : M_PI;
    q[i] = std::uniform_real_distribution<double>(lower, upper)(rng);
  }
  return q;
}

struct Attempt {
  Eigen::VectorXd q;
  double position_error;
  double orientation_error;
  int iterations;
};

// one damped least-squares descent from q
Attempt descend(const ArmModel& model, const Eigen::Isometry3d& target, std::string_view frame, Eigen::VectorXd q,
                const Eigen::VectorXd& posture, const IkOptions& options) {
  const int n = model.dof();
  Attempt attempt{q, 0.0, 0.0, 0};
  for (int iteration = 0; iteration <= options.max_iterations; ++iteration) {
    const Eigen::Matrix<double, 6, 1> error = pose_error(target, model.forward(q, frame));
    attempt = Attempt{q, error.head<3>().norm(), error.tail<3>().norm(), iteration};
    if (attempt.position_error < options.position_tolerance &&
        attempt.orientation_error < options.orientation_tolerance) {
      break;
    }
    if (iteration == options.max_iterations) break;
    // joints that would cross a limit are held there and the step is solved again without
    // them, so a joint at its stop does not stall the others
    const Jacobian full = model.jacobian(q, frame);
    // damping fades as the error does (Levenberg-Marquardt style): steady far away and near
    // singularities, fast convergence at the end, even on the workspace boundary
    const double fade = std::clamp(error.norm() / 0.05, 0.01, 1.0);
    const double lambda2 = options.damping * options.damping * fade * fade;
    Eigen::VectorXd free = Eigen::VectorXd::Ones(n);
    Eigen::VectorXd step = Eigen::VectorXd::Zero(n);
    for (int pass = 0; pass < n; ++pass) {
      const Jacobian jac = full * free.asDiagonal();
      // damped least squares for the task; an exact projector for the posture, so the
      // posture term never leaks into the task error
      const Eigen::Matrix<double, 6, 6> jjt = jac * jac.transpose() + lambda2 * Eigen::Matrix<double, 6, 6>::Identity();
      const Eigen::VectorXd task_step = jac.transpose() * jjt.ldlt().solve(error);
      const Eigen::MatrixXd exact_inverse = jac.completeOrthogonalDecomposition().pseudoInverse();
      const Eigen::MatrixXd null_space = free.asDiagonal() * (Eigen::MatrixXd::Identity(n, n) - exact_inverse * jac);
      step = task_step + null_space * (options.posture_gain * (posture - q));
      const double largest = step.cwiseAbs().maxCoeff();
      if (largest > options.max_step) step *= options.max_step / largest;
      bool clamped = false;
      for (int i = 0; i < n; ++i) {
        const JointLimits& l = model.limits()[static_cast<size_t>(i)];
        if (free[i] > 0 && (q[i] + step[i] > l.upper || q[i] + step[i] < l.lower)) {
          free[i] = 0.0;
          clamped = true;
        }
      }
      if (!clamped) break;
    }
    q = model.clamp_to_limits(q + step);
  }
  return attempt;
}

}  // namespace

Eigen::Matrix<double, 6, 1> pose_error(const Eigen::Isometry3d& target, const Eigen::Isometry3d& current) {
  Eigen::Matrix<double, 6, 1> error;
  error.head<3>() = target.translation() - current.translation();
  const Eigen::AngleAxisd rotation(target.linear() * current.linear().transpose());
  error.tail<3>() = rotation.angle() * rotation.axis();
  return error;
}

IkResult solve_ik(const ArmModel& model, const Eigen::Isometry3d& target, std::string_view frame,
                  const Eigen::VectorXd& q_start, const IkOptions& options) {
  if (q_start.size() != model.dof() || (options.posture && options.posture->size() != model.dof())) {
    throw InputError("inverse kinematics: start and posture need " + std::to_string(model.dof()) + " joints, got " +
                     std::to_string(q_start.size()) + " and " +
                     std::to_string(options.posture ? options.posture->size() : model.dof()));
  }
  const Eigen::VectorXd posture = options.posture.value_or(mid_range_posture(model));
  std::mt19937_64 rng(options.seed);
  IkResult best;
  best.position_error = std::numeric_limits<double>::infinity();
  Eigen::VectorXd start = model.clamp_to_limits(q_start);
  for (int attempt_index = 0; attempt_index <= options.restarts; ++attempt_index) {
    const Attempt attempt = descend(model, target, frame, start, posture, options);
    best.iterations += attempt.iterations;
    const bool better =
        attempt.position_error + attempt.orientation_error < best.position_error + best.orientation_error;
    if (better) {
      best.q = attempt.q;
      best.position_error = attempt.position_error;
      best.orientation_error = attempt.orientation_error;
    }
    best.converged =
        best.position_error < options.position_tolerance && best.orientation_error < options.orientation_tolerance;
    if (best.converged) break;
    start = random_configuration(model, rng);
  }
  return best;
}

}  // namespace librarian::kinematics
