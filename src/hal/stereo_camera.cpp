#include "librarian/hal/stereo_camera.h"

namespace librarian::hal {

ReturnStatus copy_latched(const cv::Mat& left, const cv::Mat& right, CameraSide side, cv::Mat& image) {
  const cv::Mat& latched = side == CameraSide::left ? left : right;
  if (latched.empty()) return ReturnStatus::error;
  latched.copyTo(image);
  return ReturnStatus::ok;
}

}  // namespace librarian::hal
