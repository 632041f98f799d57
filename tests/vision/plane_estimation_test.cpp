#include "librarian/vision/plane_estimation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "librarian/common/error.h"

namespace librarian::vision {
namespace {

constexpr double kDegrees = M_PI / 180.0;

hal::StereoCalibration calibration() {
  hal::StereoCalibration c;
  for (hal::CameraIntrinsics* camera : {&c.left, &c.right}) {
    camera->width = 640;
    camera->height = 240;
    camera->K << 555.0, 0.0, 319.5, 0.0, 555.0, 119.5, 0.0, 0.0, 1.0;
  }
  c.end_effector_frame = "tcp";
  // the end effector 10 cm behind the left camera, the right camera 90 mm to its right
  c.ee_T_left = Eigen::Translation3d(0.0, -0.05, 0.10) * Eigen::Isometry3d::Identity();
  c.ee_T_right = Eigen::Translation3d(0.09, -0.05, 0.10) * Eigen::Isometry3d::Identity();
  return c;
}

// what a camera at `left_T_camera` (in the left frame) sees of a textured plane n.p + d = 0
cv::Mat view_of_plane(const hal::CameraIntrinsics& camera, const Eigen::Isometry3d& left_T_camera, const Eigen::Vector3d& n,
                      double d, const cv::Mat& texture) {
  // plane coordinates: two axes in the plane, 0.5 mm per texture pixel
  const Eigen::Vector3d u_axis = n.cross(Eigen::Vector3d::UnitY()).normalized(), v_axis = n.cross(u_axis).normalized();
  const Eigen::Vector3d origin = -d * n;
  cv::Mat map_x(camera.height, camera.width, CV_32F), map_y(camera.height, camera.width, CV_32F);
  const Eigen::Matrix3d k_inverse = camera.K.inverse();
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      const Eigen::Vector3d ray = left_T_camera.linear() * (k_inverse * Eigen::Vector3d(u, v, 1.0));
      const Eigen::Vector3d o = left_T_camera.translation();
      const double t = -(n.dot(o) + d) / n.dot(ray);
      const Eigen::Vector3d p = o + t * ray - origin;
      map_x.at<float>(v, u) = static_cast<float>(p.dot(u_axis) / 0.0005 + texture.cols / 2.0);
      map_y.at<float>(v, u) = static_cast<float>(p.dot(v_axis) / 0.0005 + texture.rows / 2.0);
    }
  }
  cv::Mat image;
  cv::remap(texture, image, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REFLECT);
  return image;
}

cv::Mat texture() {
  cv::Mat noise(1200, 1200, CV_8U);
  cv::RNG random(7);
  random.fill(noise, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(noise, noise, {0, 0}, 2.0);
  cv::normalize(noise, noise, 0, 255, cv::NORM_MINMAX);
  return noise;
}

TEST(PlaneEstimationTest, TheFundamentalMatrixOfEquationTwoHoldsForProjectedPoints) {
  const hal::StereoCalibration c = calibration();
  const Eigen::Matrix<double, 3, 4> p = left_projection(c), q = right_projection(c);
  const Eigen::Matrix3d f = fundamental_from_projections(p, q);
  for (const Eigen::Vector3d& point : {Eigen::Vector3d(0.1, 0.05, 0.5), Eigen::Vector3d(-0.2, 0.1, 1.3), Eigen::Vector3d(0.0, -0.1, 0.3)}) {
    const Eigen::Vector3d x = p * point.homogeneous(), y = q * point.homogeneous();
    EXPECT_NEAR((y / y.z()).dot(f * (x / x.z())) / f.norm(), 0.0, 1e-9);
  }
  // parallel cameras: the epipolar lines are the image rows
  const Eigen::Vector3d line = f * Eigen::Vector3d(100, 80, 1);
  EXPECT_NEAR(-(line.x() * 250 + line.z()) / line.y(), 80.0, 1e-6);
}

TEST(PlaneEstimationTest, AKnownTiltedPlaneIsFoundWithinADegreeAndTheAlignmentFacesIt) {
  const hal::StereoCalibration c = calibration();
  const cv::Mat art = texture();
  for (double tilt : {0.0, 8.0, -6.0}) {
    // n toward the camera, turned about the vertical axis, 0.42 m away
    const Eigen::Vector3d n = Eigen::AngleAxisd(tilt * kDegrees, Eigen::Vector3d::UnitY()) * -Eigen::Vector3d::UnitZ();
    const double d = 0.42;
    const Eigen::Isometry3d left_T_right = c.ee_T_left.inverse() * c.ee_T_right;
    const cv::Mat left = view_of_plane(c.left, Eigen::Isometry3d::Identity(), n, d, art);
    const cv::Mat right = view_of_plane(c.right, left_T_right, n, d, art);
    const PlaneEstimate plane = estimate_plane(left, right, c);
    ASSERT_TRUE(plane.valid) << "tilt " << tilt;
    EXPECT_LT(std::acos(std::min(1.0, plane.normal.dot(n))), 1.0 * kDegrees) << "tilt " << tilt;
    EXPECT_NEAR(plane.distance, d, 0.005);
    EXPECT_NEAR(plane.tilt(), std::abs(tilt) * kDegrees, 1.0 * kDegrees);
    EXPECT_GT(plane.inliers, 50);
    // after the motion, the left camera looks along -n from 0.30 m
    const Eigen::Isometry3d motion = alignment_motion(plane, c, 0.30);
    const Eigen::Isometry3d left_T_new = c.ee_T_left.inverse() * motion * c.ee_T_left;
    EXPECT_LT(std::acos(std::min(1.0, left_T_new.linear().col(2).dot(-n))), 1.0 * kDegrees);
    EXPECT_NEAR(n.dot(left_T_new.translation()) + d, 0.30, 0.005);
  }
}

TEST(PlaneEstimationTest, NoTextureGivesNoPlaneAndBadInputIsAnError) {
  const hal::StereoCalibration c = calibration();
  const cv::Mat blank(240, 640, CV_8U, cv::Scalar(128));
  const PlaneEstimate plane = estimate_plane(blank, blank, c);
  EXPECT_FALSE(plane.valid);
  EXPECT_THROW(alignment_motion(plane, c, 0.3), InputError);
  EXPECT_THROW(estimate_plane(cv::Mat(), blank, c), InputError);
  EXPECT_THROW(estimate_plane(cv::Mat(100, 100, CV_8U), cv::Mat(100, 100, CV_8U), c), InputError);
}

}  // namespace
}  // namespace librarian::vision
