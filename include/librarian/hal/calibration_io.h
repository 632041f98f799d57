#pragma once
/// @file
/// Stereo calibration as JSON (calibration.json).

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

#include "librarian/hal/camera_calibration.h"

namespace librarian::hal {

/// {"end_effector_frame", "baseline_m", "left": {"width", "height", "K": 3x3 rows,
///  "distortion": [5 zeros], "ee_T_camera": 4x4 rows}, "right": {...}, "convention": text}.
nlohmann::json calibration_to_json(const StereoCalibration& calibration);

/// Reads what calibration_to_json writes. @throws InputError naming `source` and the field.
StereoCalibration calibration_from_json(const nlohmann::json& json, const std::string& source);

/// Reads a calibration file. @throws InputError naming the file.
StereoCalibration load_calibration_file(const std::filesystem::path& path);

}  // namespace librarian::hal
