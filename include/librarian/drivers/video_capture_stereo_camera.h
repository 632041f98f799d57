#pragma once
/// @file
/// A stereo pair read through OpenCV's VideoCapture (V4L2 devices on a deployment; video
/// files to replay a recording and in tests), behind the eye-in-hand camera's interface
/// (hal::StereoCamera), with its calibration from a file.

#include <filesystem>
#include <memory>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "librarian/hal/clock.h"
#include "librarian/hal/stereo_camera.h"

namespace librarian::drivers {

/// Where the two cameras are and what they must deliver.
struct VideoCaptureStereoConfig {
  /// Each camera's source: a V4L2 device (a path under /dev/, opened with cv::CAP_V4L2 and
  /// asked for the calibration's image size and the frame rate), or a video file (opened by
  /// whichever backend reads it, as it is).
  std::string left_source = "/dev/video0";
  std::string right_source = "/dev/video1";
  /// The decimated read-out's calibration (calibration.json, hal/calibration_io.h).
  /// Required: every frame must have its image size.
  std::filesystem::path calibration_file;
  /// How much finer the full read-out is (hal::finer_calibration). Range: >= 1; 1 when the
  /// cameras have no finer read-out (set_readout(full) is then refused).
  int full_readout_factor = 2;
  /// Frames a second asked of a device (0: its own rate). Range: >= 0.
  double frame_rate = 25.0;
};

/// The pair: grab() latches a frame of each camera (both grabbed, then both decoded, so the
/// two are as close in time as the devices allow) and stamps it with the robot's clock.
/// A frame that is not 8-bit, 3-channel and of the read-out's size fails the grab.
class VideoCaptureStereoCamera final : public hal::StereoCamera {
 public:
  /// @throws InputError naming the field of `config` out of range.
  VideoCaptureStereoCamera(std::string name, VideoCaptureStereoConfig config, std::shared_ptr<const hal::Clock> clock);

  using hal::StereoCamera::calibration;
  const hal::StereoCalibration& calibration(hal::Readout readout) const override;
  hal::ReturnStatus set_readout(hal::Readout readout) override;
  hal::Readout readout() const override { return readout_; }
  hal::ReturnStatus grab() override;
  hal::ReturnStatus retrieve(hal::CameraSide side, cv::Mat& image) const override;
  hal::Time grab_stamp() const override { return stamp_; }

 protected:
  /// Reads the calibration (InputError naming the file) and opens both sources (SetupError
  /// naming the one that does not open, or whose frames are not the calibration's size).
  void on_configure() override;
  hal::ReturnStatus on_read(hal::Time, hal::Duration) override { return hal::ReturnStatus::ok; }
  hal::ReturnStatus on_write(hal::Time, hal::Duration) override { return hal::ReturnStatus::ok; }

 private:
  void open(cv::VideoCapture& capture, const std::string& source, const hal::CameraIntrinsics& size,
            const char* side) const;
  // asks both devices for the read-out's image sizes; whether they took them
  bool ask_size(const hal::StereoCalibration& sizes);

  VideoCaptureStereoConfig config_;
  std::shared_ptr<const hal::Clock> clock_;
  hal::StereoCalibration calibration_;
  hal::StereoCalibration full_calibration_;
  hal::Readout readout_ = hal::Readout::decimated;
  cv::VideoCapture left_capture_;
  cv::VideoCapture right_capture_;
  cv::Mat left_;
  cv::Mat right_;
  hal::Time stamp_{0.0};
};

}  // namespace librarian::drivers
