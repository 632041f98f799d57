#include "librarian/bridge/conversions.h"

#include <gtest/gtest.h>

#include <limits>

#include "support/fake_robot.h"

namespace librarian::bridge {
namespace {

TEST(ConversionsTest, ACalibrationComesBackAsItWasPublished) {
  const hal::StereoCalibration c = testing::fake_calibration();
  const librarian_msgs::camera_info_t info = to_camera_info(c, 2);
  std::string why;
  const std::optional<hal::StereoCalibration> back = from_camera_info(info, &why);
  ASSERT_TRUE(back) << why;
  EXPECT_EQ(back->left.width, c.left.width);
  EXPECT_EQ(back->right.height, c.right.height);
  EXPECT_TRUE(back->left.K.isApprox(c.left.K));
  EXPECT_TRUE(back->ee_T_right.isApprox(c.ee_T_right));
  EXPECT_EQ(back->end_effector_frame, c.end_effector_frame);
  EXPECT_NEAR(back->baseline(), c.baseline(), 1e-12);
}

TEST(ConversionsTest, ACameraInfoThatIsNoCalibrationSaysWhy) {
  const librarian_msgs::camera_info_t good = to_camera_info(testing::fake_calibration(), 2);
  std::string why;
  librarian_msgs::camera_info_t bad = good;
  bad.width = 0;
  EXPECT_FALSE(from_camera_info(bad, &why));
  EXPECT_NE(why.find("size"), std::string::npos);
  bad = good;
  bad.left_k[0] = std::nan("");
  EXPECT_FALSE(from_camera_info(bad, &why));
  EXPECT_NE(why.find("pinhole"), std::string::npos);
  bad = good;
  bad.ee_t_left[0] = 2.0;  // a scaled rotation
  EXPECT_FALSE(from_camera_info(bad, &why));
  EXPECT_NE(why.find("rigid"), std::string::npos);
  bad = good;
  bad.full_readout_factor = 0;
  EXPECT_FALSE(from_camera_info(bad, &why));
  bad = good;
  bad.end_effector_frame.clear();
  EXPECT_FALSE(from_camera_info(bad, &why));
}

TEST(ConversionsTest, AStereoPairComesBackPixelForPixel) {
  cv::Mat left(4, 6, CV_8UC3), right(4, 6, CV_8UC3);
  cv::randu(left, 0, 255);
  cv::randu(right, 0, 255);
  const librarian_msgs::stereo_image_t pair = to_stereo_image(left, right, hal::Time(1.5), hal::Readout::full);
  EXPECT_EQ(pair.utime, 1'500'000);
  EXPECT_EQ(pair.readout, readout_code(hal::Readout::full));
  EXPECT_EQ(pair.readout, 1);
  cv::Mat l, r;
  ASSERT_TRUE(from_stereo_image(pair, l, r));
  EXPECT_EQ(cv::norm(l, left, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(r, right, cv::NORM_INF), 0.0);
  // a view of a larger image goes as its own pixels
  cv::Mat big(10, 10, CV_8UC3, cv::Scalar(1, 2, 3));
  const librarian_msgs::stereo_image_t roi =
      to_stereo_image(big(cv::Rect(2, 2, 6, 4)), right, hal::Time(0.0), hal::Readout::decimated);
  ASSERT_TRUE(from_stereo_image(roi, l, r));
  EXPECT_EQ(l.at<cv::Vec3b>(0, 0), cv::Vec3b(1, 2, 3));
}

TEST(ConversionsTest, APairWhoseSizesDisagreeIsRefused) {
  const cv::Mat image(4, 6, CV_8UC3, cv::Scalar(9, 9, 9));
  librarian_msgs::stereo_image_t pair = to_stereo_image(image, image, hal::Time(0.0), hal::Readout::decimated);
  pair.width = 5;
  cv::Mat l, r;
  EXPECT_FALSE(from_stereo_image(pair, l, r));
  pair.width = 6;
  pair.readout = 7;
  EXPECT_FALSE(from_stereo_image(pair, l, r));
  EXPECT_TRUE(l.empty());
}

TEST(ConversionsTest, RobotTimeGoesAsMicroseconds) {
  EXPECT_EQ(to_utime(hal::Time(0.002)), 2000);
  EXPECT_DOUBLE_EQ(from_utime(6'624'000).count(), 6.624);
}

hal::LaserScan a_sweep() {
  hal::LaserScan scan;
  scan.stamp = hal::Time(1.25);
  scan.angle_min = -2.0;
  scan.angle_increment = 0.5;
  scan.range_max = 8.0;
  scan.ranges = {1.0, 2.5, 8.0, 0.01, 3.125};
  return scan;
}

TEST(ConversionsTest, ALaserSweepComesBackAsItWasPublished) {
  std::string why;
  const std::optional<hal::LaserScan> back = from_laser_scan(to_laser_scan(a_sweep()), &why);
  ASSERT_TRUE(back) << why;
  EXPECT_DOUBLE_EQ(back->stamp.count(), 1.25);
  EXPECT_DOUBLE_EQ(back->bearing(4), 0.0);
  EXPECT_FLOAT_EQ(static_cast<float>(back->range_min), static_cast<float>(a_sweep().range_min));  // floats on the wire
  ASSERT_EQ(back->ranges.size(), 5u);
  EXPECT_DOUBLE_EQ(back->ranges[1], 2.5);
  EXPECT_FALSE(back->valid(2));  // range_max: no return
  EXPECT_FALSE(back->valid(3));  // nearer than range_min
}

TEST(ConversionsTest, ASweepThatIsNoSweepSaysWhyAndANonFiniteRangeIsNoReturn) {
  librarian_msgs::laser_scan_t m = to_laser_scan(a_sweep());
  std::string why;
  m.angle_increment = 0.0f;
  EXPECT_FALSE(from_laser_scan(m, &why));
  EXPECT_NE(why.find("increment"), std::string::npos) << why;
  m = to_laser_scan(a_sweep());
  m.range_min = 9.0f;
  EXPECT_FALSE(from_laser_scan(m, &why));
  EXPECT_NE(why.find("range_min"), std::string::npos) << why;
  m = to_laser_scan(a_sweep());
  m.num_ranges = 0;
  m.ranges.clear();
  EXPECT_FALSE(from_laser_scan(m, &why));
  EXPECT_NE(why.find("num_ranges"), std::string::npos) << why;
  m = to_laser_scan(a_sweep());
  m.ranges[0] = std::numeric_limits<float>::quiet_NaN();
  const std::optional<hal::LaserScan> back = from_laser_scan(m, &why);
  ASSERT_TRUE(back) << why;
  EXPECT_FALSE(back->valid(0));
}

}  // namespace
}  // namespace librarian::bridge
