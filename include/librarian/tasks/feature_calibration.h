#pragma once
/// @file
/// The visual servo's desired feature s*, as the offline calibration stores it (paper 001,
/// section 5.1: taught once with the gripper where it should be before a book).

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace librarian::tasks {

/// s*: the normalised x of the label's edge AD with the gripper where it should be, the
/// depth of that point and the gripper's opening at the time.
struct FeatureCalibration {
  double x = 0.0;      ///< normalised image x (x / z in the left optical frame), |x| <= 2
  double depth = 0.0;  ///< m, in (0, 2)
  double width = 0.0;  ///< m, in [0, 0.1]
};

/// The gripper's opening the calibration is taught at (m).
inline constexpr double kCalibrationWidth = 0.01;

/// The calibration built into the program: the output of `librarian calibrate-grasp` on
/// the built-in default scene, seed 1, with the simulated camera exact (`camera.errors` all
/// 0), the camera as its calibration has it; each seed's camera then errs around that.
FeatureCalibration default_feature_calibration();

/// Reads a calibration written by `calibrate-grasp --out`.
/// @throws InputError naming the file and the field.
FeatureCalibration load_feature_calibration(const std::filesystem::path& file);

/// The calibration in `j`, whose origin `source` names in messages.
/// @throws InputError naming the field that is missing or out of range.
FeatureCalibration parse_feature_calibration(const nlohmann::json& j, const std::string& source);

/// The calibration as JSON (the fields x, depth and width).
nlohmann::json to_json(const FeatureCalibration& calibration);

}  // namespace librarian::tasks
