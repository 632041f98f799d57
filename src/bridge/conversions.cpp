#include "librarian/bridge/conversions.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace librarian::bridge {
namespace {

void put_matrix3(const Eigen::Matrix3d& m, double* out) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out[3 * r + c] = m(r, c);
}

void put_pose(const Eigen::Isometry3d& pose, double* out) {
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out[4 * r + c] = pose.matrix()(r, c);
}

Eigen::Matrix3d matrix3(const double* in) {
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = in[3 * r + c];
  return m;
}

// a rigid transform from 16 row-major numbers, or nullopt
std::optional<Eigen::Isometry3d> pose(const double* in) {
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = in[4 * r + c];
  if (!m.allFinite() || !m.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1), 1e-9)) return std::nullopt;
  const Eigen::Matrix3d rotation = m.topLeftCorner<3, 3>();
  if (!(rotation.transpose() * rotation).isApprox(Eigen::Matrix3d::Identity(), 1e-6) || rotation.determinant() < 0.0)
    return std::nullopt;
  Eigen::Isometry3d p;
  p.matrix() = m;
  return p;
}

bool fail(std::string* why, const std::string& what) {
  if (why) *why = what;
  return false;
}

}  // namespace

std::int64_t to_utime(hal::Time time) { return std::llround(time.count() * 1e6); }
hal::Time from_utime(std::int64_t utime) { return hal::Time(static_cast<double>(utime) * 1e-6); }

librarian_msgs::laser_scan_t to_laser_scan(const hal::LaserScan& scan) {
  librarian_msgs::laser_scan_t m{};
  m.utime = to_utime(scan.stamp);
  m.angle_min = static_cast<float>(scan.angle_min);
  m.angle_increment = static_cast<float>(scan.angle_increment);
  m.range_min = static_cast<float>(scan.range_min);
  m.range_max = static_cast<float>(scan.range_max);
  const std::size_t count = std::min<std::size_t>(scan.ranges.size(), kMaxLaserRanges);
  m.num_ranges = static_cast<std::int32_t>(count);
  m.ranges.assign(scan.ranges.begin(), scan.ranges.begin() + static_cast<std::ptrdiff_t>(count));
  return m;
}

std::optional<hal::LaserScan> from_laser_scan(const librarian_msgs::laser_scan_t& m, std::string* why) {
  if (m.num_ranges < 1 || m.num_ranges > kMaxLaserRanges || m.ranges.size() != static_cast<std::size_t>(m.num_ranges)) {
    fail(why, "num_ranges " + std::to_string(m.num_ranges) + " is not in [1, 4096] or not the ranges' count");
    return std::nullopt;
  }
  if (!std::isfinite(m.angle_min) || !std::isfinite(m.angle_increment) || !(m.angle_increment > 0.0f)) {
    fail(why, "angle_min and angle_increment must be finite, the increment positive");
    return std::nullopt;
  }
  if (!std::isfinite(m.range_min) || !std::isfinite(m.range_max) || !(m.range_min >= 0.0f) ||
      !(m.range_min < m.range_max)) {
    fail(why, "range_min and range_max must be finite, with 0 <= range_min < range_max");
    return std::nullopt;
  }
  hal::LaserScan scan;
  scan.stamp = from_utime(m.utime);
  scan.angle_min = m.angle_min;
  scan.angle_increment = m.angle_increment;
  scan.range_min = m.range_min;
  scan.range_max = m.range_max;
  // a range that is not finite is no return, as range_max is
  scan.ranges.reserve(m.ranges.size());
  for (const float r : m.ranges) scan.ranges.push_back(std::isfinite(r) ? static_cast<double>(r) : scan.range_max);
  return scan;
}

std::int8_t readout_code(hal::Readout readout) {
  return readout == hal::Readout::full ? librarian_msgs::stereo_image_t::READOUT_FULL
                                       : librarian_msgs::stereo_image_t::READOUT_DECIMATED;
}

std::optional<hal::Readout> readout_of(std::int8_t code) {
  if (code == librarian_msgs::stereo_image_t::READOUT_DECIMATED) return hal::Readout::decimated;
  if (code == librarian_msgs::stereo_image_t::READOUT_FULL) return hal::Readout::full;
  return std::nullopt;
}

librarian_msgs::camera_info_t to_camera_info(const hal::StereoCalibration& decimated, int full_readout_factor) {
  librarian_msgs::camera_info_t info{};
  info.width = decimated.left.width;
  info.height = decimated.left.height;
  put_matrix3(decimated.left.K, info.left_k);
  put_matrix3(decimated.right.K, info.right_k);
  put_pose(decimated.ee_T_left, info.ee_t_left);
  put_pose(decimated.ee_T_right, info.ee_t_right);
  info.full_readout_factor = full_readout_factor;
  info.end_effector_frame = decimated.end_effector_frame;
  return info;
}

std::optional<hal::StereoCalibration> from_camera_info(const librarian_msgs::camera_info_t& info, std::string* why) {
  if (info.width <= 0 || info.height <= 0 || info.width > 16384 || info.height > 16384) {
    fail(why, "image size " + std::to_string(info.width) + "x" + std::to_string(info.height) + " out of range");
    return std::nullopt;
  }
  if (info.full_readout_factor < 1 || info.full_readout_factor > 8) {
    fail(why, "full read-out factor " + std::to_string(info.full_readout_factor) + " not in [1, 8]");
    return std::nullopt;
  }
  if (info.end_effector_frame.empty()) {
    fail(why, "no end-effector frame");
    return std::nullopt;
  }
  hal::StereoCalibration c;
  c.left.width = c.right.width = info.width;
  c.left.height = c.right.height = info.height;
  c.left.K = matrix3(info.left_k);
  c.right.K = matrix3(info.right_k);
  for (const Eigen::Matrix3d* k : {&c.left.K, &c.right.K}) {
    if (!k->allFinite() || !((*k)(0, 0) > 0.0) || !((*k)(1, 1) > 0.0) || (*k)(2, 2) != 1.0) {
      fail(why, "an intrinsic matrix that is not a pinhole's");
      return std::nullopt;
    }
  }
  const std::optional<Eigen::Isometry3d> left = pose(info.ee_t_left);
  const std::optional<Eigen::Isometry3d> right = pose(info.ee_t_right);
  if (!left || !right) {
    fail(why, "a camera pose that is not a rigid transform");
    return std::nullopt;
  }
  c.ee_T_left = *left;
  c.ee_T_right = *right;
  c.end_effector_frame = info.end_effector_frame;
  return c;
}

librarian_msgs::stereo_image_t to_stereo_image(const cv::Mat& left, const cv::Mat& right, hal::Time time,
                                               hal::Readout readout) {
  librarian_msgs::stereo_image_t pair{};
  pair.utime = to_utime(time);
  pair.width = left.cols;
  pair.height = left.rows;
  pair.readout = readout_code(readout);
  const auto bytes_of = [](const cv::Mat& image, std::vector<std::uint8_t>& out) {
    const cv::Mat packed = image.isContinuous() ? image : image.clone();
    const auto* p = packed.ptr<std::uint8_t>();
    out.assign(p, p + packed.total() * packed.elemSize());
  };
  bytes_of(left, pair.left);
  bytes_of(right, pair.right);
  pair.left_size = static_cast<std::int32_t>(pair.left.size());
  pair.right_size = static_cast<std::int32_t>(pair.right.size());
  return pair;
}

bool from_stereo_image(const librarian_msgs::stereo_image_t& pair, cv::Mat& left, cv::Mat& right) {
  if (!readout_of(pair.readout) || pair.width <= 0 || pair.height <= 0 || pair.width > 16384 || pair.height > 16384)
    return false;
  const std::size_t size = static_cast<std::size_t>(pair.width) * static_cast<std::size_t>(pair.height) * 3;
  if (pair.left.size() != size || pair.right.size() != size) return false;
  cv::Mat l(pair.height, pair.width, CV_8UC3), r(pair.height, pair.width, CV_8UC3);
  std::memcpy(l.data, pair.left.data(), size);
  std::memcpy(r.data, pair.right.data(), size);
  left = l;
  right = r;
  return true;
}

}  // namespace librarian::bridge
