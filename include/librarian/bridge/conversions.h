#pragma once
/// @file
/// The hardware interfaces' types to and from the messages on the wire.

#include <cstdint>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "librarian/hal/camera_calibration.h"
#include "librarian/hal/laser_scan.h"
#include "librarian/hal/status.h"
#include "librarian/hal/stereo_camera.h"
#include "librarian_msgs/camera_info_t.hpp"
#include "librarian_msgs/laser_scan_t.hpp"
#include "librarian_msgs/stereo_image_t.hpp"

namespace librarian::bridge {

/// Robot time as the messages' utime (us), rounded to the microsecond.
std::int64_t to_utime(hal::Time time);
hal::Time from_utime(std::int64_t utime);

/// The decimated read-out's calibration and the full read-out's factor, as published.
librarian_msgs::camera_info_t to_camera_info(const hal::StereoCalibration& decimated, int full_readout_factor);
/// The calibration a camera_info_t carries, or nullopt with `why` when it is not one (sizes
/// not positive, K or a pose not finite or not rigid, factor below 1, no frame name).
std::optional<hal::StereoCalibration> from_camera_info(const librarian_msgs::camera_info_t& info,
                                                       std::string* why = nullptr);

/// Both 8-bit BGR images (the same size) as one message, stamped `time`.
librarian_msgs::stereo_image_t to_stereo_image(const cv::Mat& left, const cv::Mat& right, hal::Time time,
                                               hal::Readout readout);
/// The images of a pair: false (and the images untouched) when the sizes do not match the
/// width and height, or the read-out code is unknown.
bool from_stereo_image(const librarian_msgs::stereo_image_t& pair, cv::Mat& left, cv::Mat& right);

/// A sweep of the laser as one message (ranges as floats; at most kMaxLaserRanges).
librarian_msgs::laser_scan_t to_laser_scan(const hal::LaserScan& scan);
/// The sweep a laser_scan_t carries, or nullopt with `why` when it is not one (no ranges or
/// more than kMaxLaserRanges, an increment that is not positive, bounds or angles not finite,
/// range_min not below range_max).
std::optional<hal::LaserScan> from_laser_scan(const librarian_msgs::laser_scan_t& message, std::string* why = nullptr);
/// The most ranges a laser_scan_t carries.
inline constexpr int kMaxLaserRanges = 4096;

std::int8_t readout_code(hal::Readout readout);
/// nullopt for a code that is no read-out.
std::optional<hal::Readout> readout_of(std::int8_t code);

}  // namespace librarian::bridge
