#include "librarian/sim/camera_errors.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "librarian/common/error.h"
#include "librarian/common/units.h"

namespace librarian::sim {
namespace {

using ::testing::HasSubstr;

hal::StereoCalibration true_pair() {
  hal::StereoCalibration c;
  for (hal::CameraIntrinsics* k : {&c.left, &c.right}) {
    k->width = 640;
    k->height = 240;
    k->K << 300.0, 0.0, 319.5, 0.0, 300.0, 119.5, 0.0, 0.0, 1.0;
  }
  c.end_effector_frame = "tcp";
  c.ee_T_left = Eigen::Translation3d(-0.045, -0.08, 0.05) * Eigen::Isometry3d::Identity();
  c.ee_T_right = Eigen::Translation3d(0.045, -0.08, 0.05) * Eigen::Isometry3d::Identity();
  return c;
}

scene::CameraErrors no_errors() {
  scene::CameraErrors e;
  e.focal = e.principal_point = e.disparity = e.hand_eye_position = e.hand_eye_rotation = e.noise = e.blur = 0.0;
  return e;
}

double sample_deviation(const std::vector<double>& values) {
  double mean = 0.0, square = 0.0;
  for (double v : values) mean += v / static_cast<double>(values.size());
  for (double v : values) square += (v - mean) * (v - mean);
  return std::sqrt(square / static_cast<double>(values.size() - 1));
}

TEST(CameraErrorsTest, WithoutErrorsTheCalibrationIsTheTruth) {
  const hal::StereoCalibration truth = true_pair();
  const hal::StereoCalibration told = calibration_with_errors(truth, no_errors(), 5);
  EXPECT_EQ(told.left.K, truth.left.K);
  EXPECT_EQ(told.right.K, truth.right.K);
  EXPECT_TRUE(told.ee_T_left.isApprox(truth.ee_T_left, 1e-15));
  EXPECT_TRUE(told.ee_T_right.isApprox(truth.ee_T_right, 1e-15));
  EXPECT_EQ(told.end_effector_frame, "tcp");
}

// over many seeds the errors spread as the settings say; the pair stays a rigid, rectified
// pair whose disparities are off only by the disparity's error
TEST(CameraErrorsTest, TheErrorsSpreadAsSetAndThePairStaysRigidAndRectified) {
  const hal::StereoCalibration truth = true_pair();
  const scene::CameraErrors errors;  // the defaults
  std::vector<double> focal, principal, disparity, shift, turn;
  for (std::uint64_t seed = 0; seed < 400; ++seed) {
    const hal::StereoCalibration told = calibration_with_errors(truth, errors, seed);
    focal.push_back(told.left.K(0, 0) / 300.0 - 1.0);
    EXPECT_EQ(told.left.K(0, 0), told.left.K(1, 1));
    EXPECT_EQ(told.left.K(0, 0), told.right.K(0, 0));
    EXPECT_EQ(told.left.K(1, 2), told.right.K(1, 2));  // rows stay rectified
    principal.push_back(told.left.K(0, 2) - 319.5);
    principal.push_back(told.left.K(1, 2) - 119.5);
    disparity.push_back(told.right.K(0, 2) - told.left.K(0, 2));
    EXPECT_NEAR(told.baseline(), truth.baseline(), 1e-12);
    const Eigen::Isometry3d left_T_right = told.ee_T_left.inverse() * told.ee_T_right;
    EXPECT_TRUE(left_T_right.isApprox(truth.ee_T_left.inverse() * truth.ee_T_right, 1e-12));
    const Eigen::Isometry3d mount_error = told.ee_T_left * truth.ee_T_left.inverse();
    const Eigen::Vector3d middle = 0.5 * (truth.ee_T_left.translation() + truth.ee_T_right.translation());
    const Eigen::Vector3d moved = mount_error * middle - middle;
    for (int axis = 0; axis < 3; ++axis) shift.push_back(moved[axis]);
    turn.push_back(units::degrees(Eigen::AngleAxisd(mount_error.linear()).angle()));
  }
  EXPECT_NEAR(sample_deviation(focal), errors.focal, 0.1 * errors.focal);
  EXPECT_NEAR(sample_deviation(principal), errors.principal_point, 0.1 * errors.principal_point);
  EXPECT_NEAR(sample_deviation(disparity), errors.disparity, 0.1 * errors.disparity);
  EXPECT_NEAR(sample_deviation(shift), errors.hand_eye_position, 0.1 * errors.hand_eye_position);
  // the angle of three N(0, s^2) axes: Maxwell, mean 2 s sqrt(2 / pi)
  double mean_turn = 0.0;
  for (double t : turn) mean_turn += t / static_cast<double>(turn.size());
  EXPECT_NEAR(mean_turn, 2.0 * errors.hand_eye_rotation * std::sqrt(2.0 / M_PI), 0.1 * errors.hand_eye_rotation);
}

TEST(CameraErrorsTest, TheSameSeedGivesTheSameCalibrationAndASettingOfZeroLeavesTheOthers) {
  const hal::StereoCalibration truth = true_pair();
  const scene::CameraErrors errors;
  const hal::StereoCalibration a = calibration_with_errors(truth, errors, 9);
  const hal::StereoCalibration b = calibration_with_errors(truth, errors, 9);
  EXPECT_EQ(a.left.K, b.left.K);
  EXPECT_TRUE(a.ee_T_right.isApprox(b.ee_T_right, 0.0));
  EXPECT_NE(calibration_with_errors(truth, errors, 10).left.K, a.left.K);
  scene::CameraErrors exact_focus = errors;
  exact_focus.focal = 0.0;
  const hal::StereoCalibration c = calibration_with_errors(truth, exact_focus, 9);
  EXPECT_EQ(c.left.K(0, 0), 300.0);
  EXPECT_EQ(c.left.K(0, 2), a.left.K(0, 2));
  EXPECT_TRUE(c.ee_T_left.isApprox(a.ee_T_left, 0.0));
}

TEST(CameraErrorsTest, BadSettingsAreNamed) {
  scene::CameraErrors errors;
  errors.hand_eye_rotation = -1.0;
  EXPECT_THAT([&] { calibration_with_errors(true_pair(), errors, 1); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("camera.errors.hand_eye_rotation")));
  errors = scene::CameraErrors{};
  errors.noise = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT([&] { ImageErrors(errors, 1); }, ::testing::ThrowsMessage<InputError>(HasSubstr("camera.errors.noise")));
  ImageErrors image_errors(scene::CameraErrors{}, 1);
  cv::Mat floating(8, 8, CV_32FC1, cv::Scalar(0.5));
  EXPECT_THROW(image_errors.apply(floating), InputError);
  cv::Mat grey(8, 8, CV_8UC1, cv::Scalar(128));
  EXPECT_THROW(image_errors.apply(grey, 0), InputError);
}

TEST(CameraErrorsTest, TheNoiseHasItsSpreadAndIsDrawnAfreshForEveryImage) {
  scene::CameraErrors errors = no_errors();
  errors.noise = 3.0;
  ImageErrors image_errors(errors, 4);
  const cv::Mat grey(240, 640, CV_8UC3, cv::Scalar(100, 128, 200));
  cv::Mat first = grey.clone(), second = grey.clone();
  image_errors.apply(first);
  image_errors.apply(second);
  EXPECT_NEAR(cv::mean(first)[1], 128.0, 0.1);
  cv::Scalar mean, deviation;
  cv::Mat signed_first;
  first.convertTo(signed_first, CV_32FC3);
  signed_first -= cv::Scalar(100, 128, 200);
  cv::meanStdDev(signed_first.reshape(1), mean, deviation);
  EXPECT_NEAR(deviation[0], 3.0, 0.1);  // rounding to whole levels adds 1/12 of a level squared
  EXPECT_GT(cv::norm(first, second, cv::NORM_L1), 0.0);
  // the same seed, the same sequence of images
  ImageErrors again(errors, 4);
  cv::Mat repeat = grey.clone();
  again.apply(repeat);
  EXPECT_EQ(cv::norm(first, repeat, cv::NORM_INF), 0.0);
}

// a sharp black-white edge: the blur spreads it over about 2 sigma each side, twice as many
// pixels of a read-out twice as fine
TEST(CameraErrorsTest, TheBlurSpreadsAnEdgeByItsSigmaInTheDecimatedReadoutsPixels) {
  scene::CameraErrors errors = no_errors();
  errors.blur = 1.0;
  ImageErrors image_errors(errors, 1);
  const auto spread = [&](int scale) {
    cv::Mat edge(16, 64 * scale, CV_8UC1, cv::Scalar(0));
    edge.colRange(32 * scale, 64 * scale).setTo(255);
    image_errors.apply(edge, scale);
    int grey = 0;  // pixels neither black nor white
    for (int u = 0; u < edge.cols; ++u) grey += edge.at<unsigned char>(8, u) > 5 && edge.at<unsigned char>(8, u) < 250;
    return grey;
  };
  const int coarse = spread(1), fine = spread(2);
  EXPECT_GE(coarse, 4);
  EXPECT_LE(coarse, 6);
  EXPECT_NEAR(fine, 2 * coarse, 2);
  cv::Mat untouched(16, 64, CV_8UC3, cv::Scalar(10, 20, 30));
  ImageErrors none(no_errors(), 1);
  cv::Mat copy = untouched.clone();
  none.apply(copy);
  EXPECT_EQ(cv::norm(copy, untouched, cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace librarian::sim
