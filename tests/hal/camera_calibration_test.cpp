#include "librarian/hal/camera_calibration.h"

#include <gtest/gtest.h>

#include "librarian/common/error.h"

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

TEST(CameraCalibrationTest, AFinerReadoutKeepsTheFieldAndEachCoarsePixelsCentre) {
  CameraIntrinsics k;
  k.width = 640;
  k.height = 240;
  k.K << 554.0, 0, 319.5, 0, 554.0, 119.5, 0, 0, 1;
  const CameraIntrinsics fine = finer_intrinsics(k, 2);
  EXPECT_EQ(fine.width, 1280);
  EXPECT_EQ(fine.height, 480);
  // the image's middle is the middle of the finer image too
  EXPECT_DOUBLE_EQ(fine.K(0, 2), 639.5);
  EXPECT_DOUBLE_EQ(fine.K(1, 2), 239.5);
  EXPECT_DOUBLE_EQ(fine.K(0, 0), 1108.0);
  EXPECT_DOUBLE_EQ(fine.K(1, 1), 1108.0);
  // a point seen at coarse pixel (u, v) is seen between fine pixels 2u and 2u + 1
  const Eigen::Vector3d point(0.031, -0.017, 0.4);
  const Eigen::Vector2d coarse = k.project(point);
  const Eigen::Vector2d fine_pixel = fine.project(point);
  EXPECT_NEAR(fine_pixel.x(), 2.0 * coarse.x() + 0.5, 1e-9);
  EXPECT_NEAR(fine_pixel.y(), 2.0 * coarse.y() + 0.5, 1e-9);
  EXPECT_EQ(finer_intrinsics(k, 1).K, k.K);
  EXPECT_THROW(finer_intrinsics(k, 0), InputError);

  StereoCalibration c;
  c.left = k;
  c.right = k;
  c.ee_T_right.translation() = Eigen::Vector3d(0.09, 0, 0);
  const StereoCalibration finer = finer_calibration(c, 3);
  EXPECT_EQ(finer.left.width, 1920);
  EXPECT_EQ(finer.right.height, 720);
  EXPECT_TRUE(finer.ee_T_right.isApprox(c.ee_T_right));
}

}  // namespace
}  // namespace librarian::hal
