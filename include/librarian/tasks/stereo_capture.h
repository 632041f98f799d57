#pragma once
/// @file
/// Stereo pairs grabbed through the camera interface: grab both, then retrieve (OpenCV
/// videoio's order for synchronised cameras).

#include <opencv2/core.hpp>

#include "librarian/hal/robot.h"

namespace librarian::tasks {

/// One synchronised pair, 8-bit BGR.
struct StereoPair {
  cv::Mat left, right;
};

/// The pair at the camera's current read-out. @throws RuntimeError when a grab or a retrieve fails.
StereoPair capture_pair(hal::Robot& robot);

/// The pair at the full read-out, the camera set back to the decimated read-out after (its
/// latched frames stay the full ones until the next grab). @throws RuntimeError on any failure.
StereoPair capture_full_pair(hal::Robot& robot);

/// The left camera's still at `readout`, where `frame` was grabbed: the frame's left image
/// itself when decimated, else a full read-out grabbed now (the camera must not have moved).
cv::Mat capture_still(hal::Robot& robot, hal::Readout readout, const StereoPair& frame);

}  // namespace librarian::tasks
