#include "librarian/hal/camera_calibration.h"

#include <gtest/gtest.h>

namespace librarian::hal {
namespace {

TEST(CameraCalibrationTest, ProjectsThroughKWithTheOpenCvConvention) {
  CameraIntrinsics k;
  k.width = 640;
  k.height = 240;
  k.K << 554.0, 0, 319.5, 0, 554.0, 119.5, 0, 0, 1;
  const Eigen::Vector2d centre = k.project(Eigen::Vector3d(0, 0, 2.0));
  EXPECT_DOUBLE_EQ(centre.x(), 319.5);
  EXPECT_DOUBLE_EQ(centre.y(), 119.5);
  const Eigen::Vector2d pixel = k.project(Eigen::Vector3d(0.1, -0.05, 0.5));
  EXPECT_NEAR(pixel.x(), 319.5 + 554.0 * 0.2, 1e-9);
  EXPECT_NEAR(pixel.y(), 119.5 - 554.0 * 0.1, 1e-9);  // negative y is up in the image
}

TEST(CameraCalibrationTest, BaselineIsTheDistanceBetweenOpticalCentres) {
  StereoCalibration c;
  c.ee_T_left.translation() = Eigen::Vector3d(-0.045, -0.1, -0.14);
  c.ee_T_right.translation() = Eigen::Vector3d(0.045, -0.1, -0.14);
  EXPECT_NEAR(c.baseline(), 0.09, 1e-15);
}

}  // namespace
}  // namespace librarian::hal
