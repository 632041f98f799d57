#pragma once
/// @file
/// The simulated base's odometry: what it reads against where the base truly stands (scene
/// key `robot.odometry`).

#include <Eigen/Core>
#include <cstdint>
#include <random>

#include "librarian/scene/scene_description.h"

namespace librarian::sim {

/// Dead reckoning with errors. Poses are (x m, y m, yaw rad) on the floor.
///
/// After reset(truth, believed) the odometry reads `believed`. Each read() then integrates
/// the base's true motion since the previous one, taken in the base's axes (forward,
/// sideways, turn): each axis scaled by 1 + its scale error (drawn once, N(0, scale^2)),
/// the position walked by N(0, position_walk^2 d) per axis and the heading by
/// N(0, yaw_walk^2 (d + |turn|)), d the distance travelled. Every read draws the same
/// numbers whatever the settings, so results depend on the seed and the sequence of reads.
class OdometryModel {
 public:
  /// @throws InputError naming the setting when one is negative or not finite.
  OdometryModel(const scene::OdometryErrors& errors, std::uint64_t seed);

  /// From now on the base stands at `truth` and the odometry reads `believed`.
  void reset(const Eigen::Vector3d& truth, const Eigen::Vector3d& believed);
  /// The pose read with the base truly at `truth`.
  Eigen::Vector3d read(const Eigen::Vector3d& truth);
  /// The twist read for the true one in the base's axes (vx, vy m/s, wz rad/s): scaled as the
  /// motion is.
  Eigen::Vector3d twist(const Eigen::Vector3d& true_twist) const;
  /// 1 + each axis's scale error, as drawn.
  const Eigen::Vector3d& scale() const { return scale_; }

 private:
  scene::OdometryErrors errors_;
  std::mt19937_64 engine_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Eigen::Vector3d scale_ = Eigen::Vector3d::Ones();
  Eigen::Vector3d truth_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d believed_ = Eigen::Vector3d::Zero();
};

}  // namespace librarian::sim
