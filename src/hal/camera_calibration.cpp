#include "librarian/hal/camera_calibration.h"

#include <string>

#include "librarian/common/error.h"

namespace librarian::hal {

Eigen::Vector2d CameraIntrinsics::project(const Eigen::Vector3d& point_in_camera) const {
  const Eigen::Vector3d homogeneous = K * (point_in_camera / point_in_camera.z());
  return homogeneous.head<2>();
}

CameraIntrinsics finer_intrinsics(const CameraIntrinsics& intrinsics, int factor) {
  if (factor < 1) throw InputError("finer_intrinsics: factor " + std::to_string(factor) + " is below 1");
  // coarse pixel u covers fine pixels factor*u .. factor*u + factor - 1, whose middle is
  // factor*u + (factor - 1)/2
  const double f = factor;
  const double shift = 0.5 * (factor - 1);
  CameraIntrinsics fine = intrinsics;
  fine.width = intrinsics.width * factor;
  fine.height = intrinsics.height * factor;
  fine.K.row(0) = f * intrinsics.K.row(0);
  fine.K.row(1) = f * intrinsics.K.row(1);
  fine.K(0, 2) += shift;
  fine.K(1, 2) += shift;
  return fine;
}

StereoCalibration finer_calibration(const StereoCalibration& calibration, int factor) {
  StereoCalibration fine = calibration;
  fine.left = finer_intrinsics(calibration.left, factor);
  fine.right = finer_intrinsics(calibration.right, factor);
  return fine;
}

}  // namespace librarian::hal
