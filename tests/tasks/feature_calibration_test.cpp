#include "librarian/tasks/feature_calibration.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "librarian/common/error.h"
#include "support/paths.h"

namespace librarian::tasks {
namespace {

using ::testing::HasSubstr;

TEST(FeatureCalibrationTest, WrittenAndReadBackFieldForField) {
  const FeatureCalibration built_in = default_feature_calibration();
  EXPECT_GT(built_in.depth, 0.0);
  EXPECT_EQ(built_in.width, kCalibrationWidth);
  testing::TempDir dir("feature_calibration");
  const auto file = dir.path() / "feature.json";
  std::ofstream(file) << to_json(built_in).dump(2);
  const FeatureCalibration read = load_feature_calibration(file);
  EXPECT_EQ(read.x, built_in.x);
  EXPECT_EQ(read.depth, built_in.depth);
  EXPECT_EQ(read.width, built_in.width);
}

TEST(FeatureCalibrationTest, EachFieldIsCheckedAndNamed) {
  const auto error_of = [](const nlohmann::json& j) {
    try {
      parse_feature_calibration(j, "s.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_THAT(error_of({{"x", 0.1}, {"depth", 0.3}}), HasSubstr("s.json: field 'width' must be a number"));
  EXPECT_THAT(error_of({{"x", 0.1}, {"depth", -1.0}, {"width", 0.01}}), HasSubstr("'depth'"));
  EXPECT_THAT(error_of({{"x", 0.1}, {"depth", 0.3}, {"width", 0.2}}), HasSubstr("'width'"));
  EXPECT_THAT(error_of({{"x", 3.0}, {"depth", 0.3}, {"width", 0.01}}), HasSubstr("'x'"));
  EXPECT_THAT(error_of({{"x", "a"}, {"depth", 0.3}, {"width", 0.01}}), HasSubstr("'x'"));
  EXPECT_THAT(error_of(nlohmann::json::array()), HasSubstr("field 'x'"));
  testing::TempDir dir("feature_calibration_bad");
  std::ofstream(dir.path() / "bad.json") << "{ not json";
  EXPECT_THAT([&] { load_feature_calibration(dir.path() / "bad.json"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("bad.json: not valid JSON")));
  EXPECT_THROW(load_feature_calibration(dir.path() / "none.json"), InputError);
}

}  // namespace
}  // namespace librarian::tasks
