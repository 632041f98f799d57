#pragma once
/// @file
/// Joint velocities for a task-space twist of the 7-DOF arm, with the redundancy resolved in
/// the null space of the task: a pull toward a posture and a push away from joint limits.

#include <Eigen/Core>
#include <vector>

#include "librarian/controllers/hybrid_control.h"
#include "librarian/kinematics/arm_model.h"

namespace librarian::controllers {

/// Tuning of resolve_twist.
struct RedundancyParameters {
  double damping = 0.005;            ///< lambda of the damped pseudo-inverse J^T (J J^T + lambda^2 I)^-1
  double singular_threshold = 0.03;  ///< below this smallest singular value of J the damping grows ...
  double singular_damping = 0.02;    ///< ... up to this at the singularity itself
  double posture_gain = 0.5;         ///< 1/s, null-space pull toward the posture
  double limit_margin = 0.2;         ///< rad: within this of a limit the repulsion starts
  double limit_gain = 2.0;           ///< rad/s at the limit itself
};

/// The joint velocities and how much they had to be scaled down.
struct JointVelocities {
  Eigen::VectorXd velocity;
  /// <= 1: every entry was multiplied by this so no joint exceeds its velocity limit (1 when
  /// none had to be). The twist is then followed in direction, slower.
  double scale = 1.0;
};

/// q_dot = J# twist + (I - J# J) (k_p (posture - q) + joint-limit repulsion), then scaled
/// uniformly into the velocity limits. `jacobian` is the tool's geometric Jacobian and `twist`
/// the tool's twist, both in the arm's base frame about the tool point.
/// @throws InputError for mismatched sizes.
JointVelocities resolve_twist(const kinematics::Jacobian& jacobian, const Twist& twist, const Eigen::VectorXd& q,
                              const Eigen::VectorXd& posture, const std::vector<kinematics::JointLimits>& limits,
                              const RedundancyParameters& parameters = {});

}  // namespace librarian::controllers
