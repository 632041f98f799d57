#pragma once
/// @file
/// The simulated stereo camera's errors: the calibration the robot is given against the
/// camera that renders, and the noise and blur of its images (scene key `camera.errors`).

#include <cstdint>

#include <opencv2/core.hpp>

#include "librarian/hal/camera_calibration.h"
#include "librarian/scene/scene_description.h"

namespace librarian::sim {

/// The calibration a robot would have been given for the true camera `truth` (its
/// decimated read-out, a rectified pair): the pair's focal length and principal point off by
/// errors drawn from `errors`, the right camera's horizontal principal point further off by
/// the disparity's error, and the pair's mount on the tool moved and turned by one drawn
/// error (both cameras together, about the pair's midpoint). The draws come from `seed` alone, in a
/// fixed order, whatever the settings: a setting of 0 leaves that part exact and the others
/// as they were.
/// @throws InputError when a setting is negative or not finite.
hal::StereoCalibration calibration_with_errors(const hal::StereoCalibration& truth, const scene::CameraErrors& errors,
                                               std::uint64_t seed);

/// What the camera's images suffer: a Gaussian blur (defocus), then white noise on every
/// channel of every pixel, drawn afresh for each image from one seeded stream. Same seed and
/// sequence of images, same results.
class ImageErrors {
 public:
  /// @throws InputError when a setting is negative or not finite.
  ImageErrors(const scene::CameraErrors& errors, std::uint64_t seed);

  /// Degrades `image` (8-bit, 1 or 3 channels) in place; `scale` is how many times finer
  /// than the decimated read-out it is (the blur is given in the decimated read-out's pixels,
  /// so it spans `scale` times as many of a finer image's). @throws InputError for another
  /// image type or a scale below 1.
  void apply(cv::Mat& image, int scale = 1);

 private:
  double noise_ = 0.0;
  double blur_ = 0.0;
  cv::RNG random_;
};

}  // namespace librarian::sim
