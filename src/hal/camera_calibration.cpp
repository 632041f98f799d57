#include "librarian/hal/camera_calibration.h"

namespace librarian::hal {

Eigen::Vector2d CameraIntrinsics::project(const Eigen::Vector3d& point_in_camera) const {
  const Eigen::Vector3d homogeneous = K * (point_in_camera / point_in_camera.z());
  return homogeneous.head<2>();
}

}  // namespace librarian::hal
