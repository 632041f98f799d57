#pragma once
// what the evaluation commands share: one stereo pair grabbed through the camera interface,
// and the base's planar pose as a 3-D transform

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "librarian/common/error.h"
#include "librarian/hal/robot.h"

namespace librarian::app {

struct StereoPair {
  cv::Mat left, right;
};

// grab both, then retrieve (the OpenCV videoio order); any failure is a runtime error
inline StereoPair capture_pair(hal::Robot& robot) {
  StereoPair pair;
  if (robot.camera->grab() != hal::ReturnStatus::ok ||
      robot.camera->retrieve(hal::CameraSide::left, pair.left) != hal::ReturnStatus::ok ||
      robot.camera->retrieve(hal::CameraSide::right, pair.right) != hal::ReturnStatus::ok) {
    throw RuntimeError("the stereo camera failed to grab");
  }
  return pair;
}

// the pair at the full read-out, the camera back at the decimated read-out after (its
// latched frames stay the full ones until the next grab); any failure is a runtime error
inline StereoPair capture_full_pair(hal::Robot& robot) {
  if (robot.camera->set_readout(hal::Readout::full) != hal::ReturnStatus::ok) {
    throw RuntimeError("the stereo camera refused its full read-out");
  }
  StereoPair pair;
  const bool grabbed = robot.camera->grab() == hal::ReturnStatus::ok &&
                       robot.camera->retrieve(hal::CameraSide::left, pair.left) == hal::ReturnStatus::ok &&
                       robot.camera->retrieve(hal::CameraSide::right, pair.right) == hal::ReturnStatus::ok;
  if (robot.camera->set_readout(hal::Readout::decimated) != hal::ReturnStatus::ok || !grabbed) {
    throw RuntimeError("the stereo camera failed to grab at its full read-out");
  }
  return pair;
}

// the left camera's still at `readout`, where `frame` was grabbed (the frame's left image
// itself when decimated)
inline cv::Mat capture_still(hal::Robot& robot, hal::Readout readout, const StereoPair& frame) {
  return readout == hal::Readout::decimated ? frame.left : capture_full_pair(robot).left;
}

// x, y (m) and yaw (rad) on the floor
inline Eigen::Isometry3d planar_pose(double x, double y, double yaw) {
  return Eigen::Translation3d(x, y, 0.0) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
}

}  // namespace librarian::app
