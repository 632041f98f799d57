#pragma once
/// @file
/// The laws of the hybrid force/vision reach (paper 001, section 5.1, eqs. 14-18) under the
/// Task Frame Formalism: a selection matrix splits the task directions between an image-based
/// visual servo and a force law. They know nothing about the robot: features, forces and
/// depths in, twists out.

#include <Eigen/Geometry>
#include <initializer_list>

#include "librarian/common/units.h"

namespace librarian::controllers {

/// A twist [v; w]: linear velocity (m/s) then angular velocity (rad/s).
using Twist = Eigen::Matrix<double, 6, 1>;
/// Diagonal 6x6 selection matrix S of the TFF: 1 on the directions the visual servo controls,
/// 0 on those the force law controls.
using SelectionMatrix = Eigen::Matrix<double, 6, 6>;

/// Axis indices of a twist.
namespace axis {
inline constexpr int vx = 0, vy = 1, vz = 2, wx = 3, wy = 4, wz = 5;
}

/// The screw transform aTb (eq. 18): maps a twist of a rigid body expressed in frame b, about
/// b's origin, to the same motion expressed in frame a, about a's origin.
Eigen::Matrix<double, 6, 6> screw_transform(const Eigen::Isometry3d& a_T_b);

/// S with ones on `vision_axes` (indices of axis::).
SelectionMatrix selection_matrix(std::initializer_list<int> vision_axes);

/// tau = S tau_vision + (I - S) tau_force.
Twist hybrid_twist(const SelectionMatrix& selection, const Twist& vision, const Twist& force);

/// Tuning of the visual servo (eq. 16).
struct VisualServoParameters {
  double gain = 4.0;        ///< lambda, 1/s: the error decays as exp(-lambda t)
  double max_speed = 0.04;  ///< m/s, the lateral speed is clipped here
};

/// Where the feature should sit: s* was learned at depth `depth`; the point's lateral offset
/// in the camera frame, s* Z*, does not change when the camera moves along its y-z plane, so
/// at depth Z the desired feature is s* Z* / Z.
struct FeatureTarget {
  double x = 0.0;      ///< s*, normalised image x (x / z in the left optical frame)
  double depth = 0.3;  ///< Z* (m) at which s* was stored
  double at_depth(double depth_now) const { return x * depth / depth_now; }
};

/// Eqs. 15-17 for s = E_x, the normalised x of the centre of the label's edge AD. The
/// interaction matrix of a point's x for a translation along the camera's x is -1/Z, so
/// tau_c = -lambda L^+ (s - s*) = lambda Z (s - s*) along x of the camera frame, clipped to
/// max_speed. @throws InputError for a non-positive depth or gain, or a non-finite feature.
Twist lateral_visual_servo(double feature, const FeatureTarget& target, double depth,
                           const VisualServoParameters& parameters = {});

/// Tuning of the roll servo: the one more degree of freedom a tilted book takes (paper 001,
/// section 5.1), the tool's roll about the direction into the books.
struct RollServoParameters {
  double gain = 4.0;      ///< 1/s: the roll error decays as exp(-gain t)
  double max_rate = 0.5;  ///< rad/s, the roll rate is clipped here
  /// rad: a lean measured smaller than this is an upright book's, and the tool stays upright
  /// (see docs/grasp.md for why 4 degrees). Range: >= 0.
  double upright_band = units::radians(4.0);
};

/// The roll the tool should have for a book leaning `lean` (rad, positive with its top to the
/// right, measured on the books' plane from the label's edge AD): the lean itself, or 0 within
/// the upright band.
double roll_target(double lean, const RollServoParameters& parameters = {});

/// The roll law: w_z = gain (roll_target(lean) - roll), clipped to max_rate, about the task's
/// z (into the books), for a tool rolled `roll` (rad) about that axis. The lean is measured in
/// the task frame, so it does not change as the tool rolls: the error decays exponentially.
/// @throws InputError for a non-finite lean or roll, or a non-positive gain or rate.
Twist roll_visual_servo(double lean, double roll, const RollServoParameters& parameters = {});

/// Tuning of the force law along the direction perpendicular to the books.
struct ForceLawParameters {
  double desired_force = 1.0;  ///< f*, N, the push on the books
  double gain = 0.03;          ///< m/s per N of force error
  double max_speed = 0.03;     ///< m/s, the approach speed in free space
};

/// The velocity (m/s, positive toward the books) that drives the push `pushing_force` (N, the
/// force the books exert back on the tool, positive when in contact) to f*:
/// v = gain (f* - f), clipped to +-max_speed.
double force_law(double pushing_force, const ForceLawParameters& parameters);

}  // namespace librarian::controllers
