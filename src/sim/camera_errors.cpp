#include "librarian/sim/camera_errors.h"

#include <cmath>
#include <random>
#include <string>

#include <opencv2/imgproc.hpp>

#include "librarian/common/error.h"
#include "librarian/common/units.h"

namespace librarian::sim {
namespace {

void check_setting(const char* name, double value) {
  if (!(std::isfinite(value) && value >= 0.0))
    throw InputError(std::string("camera.errors.") + name + ": must be a finite number, at least 0");
}

void check(const scene::CameraErrors& errors) {
  check_setting("focal", errors.focal);
  check_setting("principal_point", errors.principal_point);
  check_setting("disparity", errors.disparity);
  check_setting("hand_eye_position", errors.hand_eye_position);
  check_setting("hand_eye_rotation", errors.hand_eye_rotation);
  check_setting("noise", errors.noise);
  check_setting("blur", errors.blur);
}

class Draws {
 public:
  explicit Draws(std::uint64_t seed) : engine_(seed) {}
  double normal(double sd) { return sd * normal_(engine_); }
  Eigen::Vector3d normal3(double sd) {
    const double x = normal(sd), y = normal(sd), z = normal(sd);
    return {x, y, z};
  }

 private:
  std::mt19937_64 engine_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

hal::CameraIntrinsics intrinsics_with_errors(hal::CameraIntrinsics k, double focal, const Eigen::Vector2d& principal) {
  k.K(0, 0) *= 1.0 + focal;
  k.K(1, 1) *= 1.0 + focal;
  k.K(0, 2) += principal.x();
  k.K(1, 2) += principal.y();
  return k;
}

}  // namespace

hal::StereoCalibration calibration_with_errors(const hal::StereoCalibration& truth, const scene::CameraErrors& errors,
                                               std::uint64_t seed) {
  check(errors);
  Draws draws(seed);
  hal::StereoCalibration c = truth;
  // the rectified pair's intrinsics, and the right's principal point off by the disparity's
  const double focal = draws.normal(errors.focal);
  const double cx = draws.normal(errors.principal_point), cy = draws.normal(errors.principal_point);
  const double disparity = draws.normal(errors.disparity);
  c.left = intrinsics_with_errors(truth.left, focal, {cx, cy});
  c.right = intrinsics_with_errors(truth.right, focal, {cx + disparity, cy});
  // the mount's error, about the pair's midpoint on the tool
  const Eigen::Vector3d shift = draws.normal3(errors.hand_eye_position);
  const Eigen::Vector3d turn = draws.normal3(units::radians(errors.hand_eye_rotation));
  const Eigen::Vector3d middle = 0.5 * (truth.ee_T_left.translation() + truth.ee_T_right.translation());
  Eigen::Isometry3d mount_error = Eigen::Isometry3d::Identity();
  if (turn.norm() > 0.0) mount_error.linear() = Eigen::AngleAxisd(turn.norm(), turn.normalized()).toRotationMatrix();
  mount_error.translation() = middle + shift - mount_error.linear() * middle;
  c.ee_T_left = mount_error * truth.ee_T_left;
  c.ee_T_right = mount_error * truth.ee_T_right;
  return c;
}

ImageErrors::ImageErrors(const scene::CameraErrors& errors, std::uint64_t seed)
    : noise_(errors.noise), blur_(errors.blur), random_(seed) {
  check(errors);
}

void ImageErrors::apply(cv::Mat& image, int scale) {
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3))
    throw InputError("camera image errors: the image must be 8-bit with 1 or 3 channels");
  if (scale < 1) throw InputError("camera image errors: the read-out's scale must be at least 1");
  if (image.empty()) return;
  if (blur_ > 0.0) cv::GaussianBlur(image, image, cv::Size(0, 0), blur_ * scale);
  if (noise_ > 0.0) {
    cv::Mat noise(image.size(), CV_MAKETYPE(CV_32F, image.channels()));
    random_.fill(noise, cv::RNG::NORMAL, 0.0, noise_);
    cv::Mat noisy;
    image.convertTo(noisy, noise.type());
    noisy += noise;
    noisy.convertTo(image, image.type());  // rounds and saturates to 0..255
  }
}

}  // namespace librarian::sim
