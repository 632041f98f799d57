#include "librarian/hal/calibration_io.h"

#include <fstream>

#include "librarian/common/error.h"

namespace librarian::hal {
namespace {

using nlohmann::json;

template <int Rows, int Cols>
json matrix_to_json(const Eigen::Matrix<double, Rows, Cols>& m) {
  json rows = json::array();
  for (int r = 0; r < Rows; ++r) {
    json row = json::array();
    for (int c = 0; c < Cols; ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

template <int Rows, int Cols>
Eigen::Matrix<double, Rows, Cols> matrix_from_json(const json& value, const std::string& where) {
  if (!value.is_array() || value.size() != Rows) {
    throw InputError(where + ": expected " + std::to_string(Rows) + " rows of " + std::to_string(Cols) + " numbers");
  }
  Eigen::Matrix<double, Rows, Cols> m;
  for (int r = 0; r < Rows; ++r) {
    const json& row = value[static_cast<size_t>(r)];
    if (!row.is_array() || row.size() != Cols) {
      throw InputError(where + ": row " + std::to_string(r + 1) + " must have " + std::to_string(Cols) + " numbers");
    }
    for (int c = 0; c < Cols; ++c) {
      if (!row[static_cast<size_t>(c)].is_number()) throw InputError(where + ": entries must be numbers");
      m(r, c) = row[static_cast<size_t>(c)].get<double>();
    }
  }
  return m;
}

json camera_to_json(const CameraIntrinsics& k, const Eigen::Isometry3d& ee_T_camera) {
  return {{"width", k.width},
          {"height", k.height},
          {"K", matrix_to_json<3, 3>(k.K)},
          {"distortion", json::array({0.0, 0.0, 0.0, 0.0, 0.0})},
          {"ee_T_camera", matrix_to_json<4, 4>(ee_T_camera.matrix())}};
}

const json& field(const json& object, const char* key, const std::string& where) {
  if (!object.is_object() || !object.contains(key)) throw InputError(where + ": missing field '" + key + "'");
  return object.at(key);
}

void camera_from_json(const json& value, const std::string& where, CameraIntrinsics& k, Eigen::Isometry3d& pose) {
  const json& width = field(value, "width", where);
  const json& height = field(value, "height", where);
  if (!width.is_number_integer() || !height.is_number_integer() || width.get<int>() <= 0 || height.get<int>() <= 0) {
    throw InputError(where + ": width and height must be positive integers");
  }
  k.width = width.get<int>();
  k.height = height.get<int>();
  k.K = matrix_from_json<3, 3>(field(value, "K", where), where + ".K");
  pose.matrix() = matrix_from_json<4, 4>(field(value, "ee_T_camera", where), where + ".ee_T_camera");
}

}  // namespace

nlohmann::json calibration_to_json(const StereoCalibration& calibration) {
  return {{"convention",
           "pinhole, OpenCV pixel convention (origin at the centre of the top-left pixel, u right, v down); "
           "optical frames x right, y down, z forward; ee_T_camera maps camera coordinates into the "
           "end-effector frame; metres"},
          {"end_effector_frame", calibration.end_effector_frame},
          {"baseline_m", calibration.baseline()},
          {"left", camera_to_json(calibration.left, calibration.ee_T_left)},
          {"right", camera_to_json(calibration.right, calibration.ee_T_right)}};
}

StereoCalibration calibration_from_json(const nlohmann::json& json, const std::string& source) {
  StereoCalibration calibration;
  const auto& frame = field(json, "end_effector_frame", source);
  if (!frame.is_string()) throw InputError(source + ": end_effector_frame must be a string");
  calibration.end_effector_frame = frame.get<std::string>();
  camera_from_json(field(json, "left", source), source + ": left", calibration.left, calibration.ee_T_left);
  camera_from_json(field(json, "right", source), source + ": right", calibration.right, calibration.ee_T_right);
  return calibration;
}

StereoCalibration load_calibration_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot open calibration file");
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path.string() + ": not valid JSON (" + e.what() + ")");
  }
  return calibration_from_json(json, path.string());
}

}  // namespace librarian::hal
