#pragma once
/// @file
/// Stereo calibration: intrinsics of each camera and their pose on the end effector.

#include <Eigen/Geometry>
#include <string>

namespace librarian::hal {

/// Pinhole intrinsics in OpenCV's convention: pixel (u, v) = K [x/z, y/z, 1] with the
/// origin at the centre of the top-left pixel, u right, v down; no distortion.
struct CameraIntrinsics {
  int width = 0;
  int height = 0;
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();

  /// Projects a point given in this camera's optical frame (x right, y down, z forward).
  Eigen::Vector2d project(const Eigen::Vector3d& point_in_camera) const;
};

/// The intrinsics of the same camera read out `factor` times finer in each direction over
/// the same field of view (an imager decimated less): focal lengths and size times
/// `factor`, the principal point moved so that each coarse pixel's centre stays the centre
/// of the fine pixels it covers.
/// @throws InputError for a factor below 1
CameraIntrinsics finer_intrinsics(const CameraIntrinsics& intrinsics, int factor);

/// Calibration of an eye-in-hand stereo pair.
struct StereoCalibration {
  CameraIntrinsics left;
  CameraIntrinsics right;
  /// Name of the end-effector frame the extrinsics refer to (a frame of the arm model).
  std::string end_effector_frame;
  /// Pose of each optical frame in the end-effector frame (camera -> end-effector).
  Eigen::Isometry3d ee_T_left = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d ee_T_right = Eigen::Isometry3d::Identity();

  /// Distance between the two optical centres (m).
  double baseline() const { return (ee_T_right.translation() - ee_T_left.translation()).norm(); }
};

/// Both cameras' intrinsics read out `factor` times finer (finer_intrinsics); the
/// extrinsics are the same.
/// @throws InputError for a factor below 1
StereoCalibration finer_calibration(const StereoCalibration& calibration, int factor);

}  // namespace librarian::hal
