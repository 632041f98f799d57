#include "librarian/drivers/video_capture_stereo_camera.h"

#include <cmath>
#include <system_error>
#include <utility>

#include "librarian/common/error.h"
#include "librarian/hal/calibration_io.h"

namespace librarian::drivers {
namespace {

bool is_device(const std::string& source) { return source.rfind("/dev/", 0) == 0; }

bool has_size(const cv::Mat& frame, const hal::CameraIntrinsics& size) {
  return frame.type() == CV_8UC3 && frame.cols == size.width && frame.rows == size.height;
}

}  // namespace

VideoCaptureStereoCamera::VideoCaptureStereoCamera(std::string name, VideoCaptureStereoConfig config,
                                                   std::shared_ptr<const hal::Clock> clock)
    : hal::StereoCamera(std::move(name)), config_(std::move(config)), clock_(std::move(clock)) {
  const auto require = [](bool ok, const std::string& field, const std::string& range) {
    if (!ok) throw InputError("stereo camera config: " + field + " must be " + range);
  };
  require(!config_.left_source.empty() && !config_.right_source.empty(), "left_source and right_source",
          "a device path or a video file each");
  require(!config_.calibration_file.empty(), "calibration_file", "the calibration.json of the pair");
  require(config_.full_readout_factor >= 1, "full_readout_factor", ">= 1");
  require(std::isfinite(config_.frame_rate) && config_.frame_rate >= 0.0, "frame_rate", ">= 0 frames a second");
  require(clock_ != nullptr, "the clock", "given (the robot's, that stamps the grabs)");
}

const hal::StereoCalibration& VideoCaptureStereoCamera::calibration(hal::Readout readout) const {
  return readout == hal::Readout::full ? full_calibration_ : calibration_;
}

void VideoCaptureStereoCamera::open(cv::VideoCapture& capture, const std::string& source,
                                    const hal::CameraIntrinsics& size, const char* side) const {
  const bool device = is_device(source);
  std::error_code ignored;
  if (!device && !std::filesystem::is_regular_file(source, ignored)) {
    throw hal::SetupError(name() + ": the " + side + " camera's source '" + source + "' is no video file");
  }
  if (!capture.open(source, device ? cv::CAP_V4L2 : cv::CAP_ANY) || !capture.isOpened()) {
    throw hal::SetupError(name() + ": cannot open the " + side + " camera's source '" + source + "'");
  }
  if (device) {
    capture.set(cv::CAP_PROP_FRAME_WIDTH, size.width);
    capture.set(cv::CAP_PROP_FRAME_HEIGHT, size.height);
    if (config_.frame_rate > 0.0) capture.set(cv::CAP_PROP_FPS, config_.frame_rate);
  }
  const int width = static_cast<int>(capture.get(cv::CAP_PROP_FRAME_WIDTH));
  const int height = static_cast<int>(capture.get(cv::CAP_PROP_FRAME_HEIGHT));
  if (width != size.width || height != size.height) {
    throw hal::SetupError(name() + ": the " + side + " camera's source '" + source + "' gives " +
                          std::to_string(width) + "x" + std::to_string(height) + " frames, the calibration (" +
                          config_.calibration_file.string() + ") is for " + std::to_string(size.width) + "x" +
                          std::to_string(size.height));
  }
}

void VideoCaptureStereoCamera::on_configure() {
  calibration_ = hal::load_calibration_file(config_.calibration_file);
  full_calibration_ = hal::finer_calibration(calibration_, config_.full_readout_factor);
  readout_ = hal::Readout::decimated;
  left_.release();
  right_.release();
  open(left_capture_, config_.left_source, calibration_.left, "left");
  open(right_capture_, config_.right_source, calibration_.right, "right");
}

bool VideoCaptureStereoCamera::ask_size(const hal::StereoCalibration& sizes) {
  for (const auto& [capture, size] : {std::pair{&left_capture_, sizes.left}, std::pair{&right_capture_, sizes.right}}) {
    capture->set(cv::CAP_PROP_FRAME_WIDTH, size.width);
    capture->set(cv::CAP_PROP_FRAME_HEIGHT, size.height);
    if (static_cast<int>(capture->get(cv::CAP_PROP_FRAME_WIDTH)) != size.width ||
        static_cast<int>(capture->get(cv::CAP_PROP_FRAME_HEIGHT)) != size.height) {
      return false;
    }
  }
  return true;
}

hal::ReturnStatus VideoCaptureStereoCamera::set_readout(hal::Readout readout) {
  if (state() == hal::LifecycleState::unconfigured) return hal::ReturnStatus::error;
  if (readout == readout_) return hal::ReturnStatus::ok;
  // a file has the one size it was recorded at; a device is asked, and may refuse
  const bool devices = is_device(config_.left_source) && is_device(config_.right_source);
  if (!devices || config_.full_readout_factor == 1 || !ask_size(calibration(readout))) {
    if (devices) ask_size(calibration(readout_));
    return hal::ReturnStatus::error;
  }
  readout_ = readout;
  return hal::ReturnStatus::ok;
}

hal::ReturnStatus VideoCaptureStereoCamera::grab() {
  if (state() != hal::LifecycleState::active) return hal::ReturnStatus::error;
  // both latched first, then decoded: the pair is as close in time as the two devices allow
  const bool grabbed = left_capture_.grab() && right_capture_.grab();
  const hal::Time stamp = clock_->now();
  const bool decoded = grabbed && left_capture_.retrieve(left_) && right_capture_.retrieve(right_);
  const hal::StereoCalibration& sizes = calibration(readout_);
  if (!decoded || !has_size(left_, sizes.left) || !has_size(right_, sizes.right)) {
    left_.release();
    right_.release();
    return hal::ReturnStatus::error;
  }
  stamp_ = stamp;
  return hal::ReturnStatus::ok;
}

hal::ReturnStatus VideoCaptureStereoCamera::retrieve(hal::CameraSide side, cv::Mat& image) const {
  return hal::copy_latched(left_, right_, side, image);
}

}  // namespace librarian::drivers
