#pragma once
/// @file
/// The eye-in-hand stereo camera: grab both, then retrieve.

#include <opencv2/core.hpp>

#include "librarian/hal/camera_calibration.h"
#include "librarian/hal/hardware_component.h"

namespace librarian::hal {

enum class CameraSide { left, right };

/// How the imagers are read out. The MEGA-D's two CMOS imagers (1280x1024) stream decimated
/// by two in each direction (25 frames a second at 644x512, more in a subwindow: the papers'
/// 640x240). Read out in full they give twice the pixels each way over the same field of
/// view, at 7.5 frames a second: for views the camera holds still, such as reading a label.
enum class Readout { decimated, full };

/// A synchronised stereo pair (OpenCV videoio's pattern): grab() latches one frame from each
/// camera at the same instant, retrieve() then hands them out. read() and write() do nothing
/// for a camera; the cycle's clock is what grab() stamps.
class StereoCamera : public HardwareComponent {
 public:
  using HardwareComponent::HardwareComponent;

  /// The calibration of the frames of one read-out (the same extrinsics; a full read-out's
  /// intrinsics are finer_calibration's of the decimated one).
  virtual const StereoCalibration& calibration(Readout readout) const = 0;
  /// The decimated read-out's calibration, the one the video frames are seen with.
  const StereoCalibration& calibration() const { return calibration(Readout::decimated); }
  /// Selects the read-out of the frames grab() latches from now on (decimated when
  /// configured). `error` when not configured or the camera refused.
  virtual ReturnStatus set_readout(Readout readout) = 0;
  virtual Readout readout() const = 0;
  /// Latches a frame from both cameras. `error` when not active or a camera failed.
  virtual ReturnStatus grab() = 0;
  /// Copies out the latched frame of one camera as 8-bit BGR, at the read-out it was
  /// grabbed with. `error` before any grab().
  virtual ReturnStatus retrieve(CameraSide side, cv::Mat& image) const = 0;
  /// Robot-clock time of the last grab().
  virtual Time grab_stamp() const = 0;
};

/// What every camera's retrieve() does with the pair its grab() latched: copies out `side`'s
/// image; `error` while that image is empty (nothing grabbed yet).
ReturnStatus copy_latched(const cv::Mat& left, const cv::Mat& right, CameraSide side, cv::Mat& image);

}  // namespace librarian::hal
