#pragma once
/// @file
/// Inverse kinematics by damped least squares with a null-space posture term and joint limits.

#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string_view>

#include "librarian/kinematics/arm_model.h"

namespace librarian::kinematics {

/// Tuning of solve_ik. The defaults reach PA-10 poses to well under 1 mm and 0.01 rad.
struct IkOptions {
  int max_iterations = 200;
  /// Damping lambda of (J J^T + lambda^2 I); larger is steadier near singularities.
  double damping = 0.02;
  /// Largest joint step per iteration (rad), so a far target is approached in small steps.
  double max_step = 0.2;
  /// Gain of the null-space pull toward `posture` (or the middle of the joint ranges).
  double posture_gain = 0.1;
  std::optional<Eigen::VectorXd> posture;
  double position_tolerance = 1e-5;     ///< m
  double orientation_tolerance = 1e-4;  ///< rad
  /// Extra attempts from seeded random starts when the first one does not converge.
  int restarts = 20;
  std::uint64_t seed = 1;
};

/// Outcome of solve_ik. `q` always respects the joint limits.
struct IkResult {
  bool converged = false;
  Eigen::VectorXd q;
  double position_error = 0.0;     ///< m
  double orientation_error = 0.0;  ///< rad
  int iterations = 0;              ///< over all attempts
};

/// Finds joint positions that put `frame` at `target` (in the model's base frame), starting
/// from `q_start`. Deterministic for a given seed. @throws InputError when q_start or the
/// posture has the wrong size.
IkResult solve_ik(const ArmModel& model, const Eigen::Isometry3d& target, std::string_view frame,
                  const Eigen::VectorXd& q_start, const IkOptions& options = {});

/// Pose error [position; rotation vector] of `current` toward `target`, in the base frame.
Eigen::Matrix<double, 6, 1> pose_error(const Eigen::Isometry3d& target, const Eigen::Isometry3d& current);

}  // namespace librarian::kinematics
