#pragma once
/// @file
/// The eye-in-hand stereo camera: grab both, then retrieve.

#include <opencv2/core.hpp>

#include "librarian/hal/camera_calibration.h"
#include "librarian/hal/hardware_component.h"

namespace librarian::hal {

enum class CameraSide { left, right };

/// A synchronised stereo pair (OpenCV videoio's pattern): grab() latches one frame from each
/// camera at the same instant, retrieve() then hands them out. read() and write() do nothing
/// for a camera; the cycle's clock is what grab() stamps.
class StereoCamera : public HardwareComponent {
 public:
  using HardwareComponent::HardwareComponent;

  virtual const StereoCalibration& calibration() const = 0;
  /// Latches a frame from both cameras. `error` when not active or a camera failed.
  virtual ReturnStatus grab() = 0;
  /// Copies out the latched frame of one camera as 8-bit BGR. `error` before any grab().
  virtual ReturnStatus retrieve(CameraSide side, cv::Mat& image) const = 0;
  /// Robot-clock time of the last grab().
  virtual Time grab_stamp() const = 0;
};

}  // namespace librarian::hal
