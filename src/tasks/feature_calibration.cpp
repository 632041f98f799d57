#include "librarian/tasks/feature_calibration.h"

#include <cmath>
#include <fstream>

#include "librarian/common/error.h"

namespace librarian::tasks {

FeatureCalibration default_feature_calibration() {
  // `librarian calibrate-grasp` on the built-in default scene, seed 1
  return {0.10269863514919263, 0.3778467572507137, kCalibrationWidth};
}

FeatureCalibration parse_feature_calibration(const nlohmann::json& j, const std::string& source) {
  FeatureCalibration c;
  for (const char* key : {"x", "depth", "width"}) {
    if (!j.contains(key) || !j[key].is_number()) throw InputError(source + ": field '" + key + "' must be a number");
  }
  c.x = j["x"].get<double>();
  c.depth = j["depth"].get<double>();
  c.width = j["width"].get<double>();
  if (!(c.depth > 0.0 && c.depth < 2.0)) throw InputError(source + ": field 'depth' must be in (0, 2) m");
  if (!(c.width >= 0.0 && c.width <= 0.1)) throw InputError(source + ": field 'width' must be in [0, 0.1] m");
  if (!std::isfinite(c.x) || std::abs(c.x) > 2.0) {
    throw InputError(source + ": field 'x' is not a normalised image coordinate");
  }
  return c;
}

FeatureCalibration load_feature_calibration(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot be read");
  try {
    return parse_feature_calibration(nlohmann::json::parse(in), file.string());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string() + ": not valid JSON: " + e.what());
  }
}

nlohmann::json to_json(const FeatureCalibration& c) { return {{"x", c.x}, {"depth", c.depth}, {"width", c.width}}; }

}  // namespace librarian::tasks
