#include "librarian/hal/calibration_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "librarian/common/error.h"
#include "support/paths.h"

namespace librarian::hal {
namespace {

StereoCalibration sample() {
  StereoCalibration c;
  c.left.width = c.right.width = 640;
  c.left.height = c.right.height = 240;
  c.left.K << 554.0, 0, 319.5, 0, 554.0, 119.5, 0, 0, 1;
  c.right.K = c.left.K;
  c.end_effector_frame = "tcp";
  c.ee_T_left.translation() = Eigen::Vector3d(-0.045, -0.1, -0.14);
  c.ee_T_right.translation() = Eigen::Vector3d(0.045, -0.1, -0.14);
  return c;
}

TEST(CalibrationIoTest, RoundTripsThroughJson) {
  const StereoCalibration original = sample();
  const nlohmann::json json = calibration_to_json(original);
  EXPECT_NEAR(json.at("baseline_m").get<double>(), 0.09, 1e-12);
  const StereoCalibration back = calibration_from_json(json, "test");
  EXPECT_EQ(back.end_effector_frame, "tcp");
  EXPECT_TRUE(back.left.K.isApprox(original.left.K));
  EXPECT_TRUE(back.ee_T_right.isApprox(original.ee_T_right));
  EXPECT_EQ(back.right.width, 640);
}

TEST(CalibrationIoTest, MissingFieldsAndBadFilesAreNamed) {
  nlohmann::json json = calibration_to_json(sample());
  json["left"].erase("K");
  EXPECT_THAT([&] { calibration_from_json(json, "calib.json"); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("calib.json: left: missing field 'K'")));
  testing::TempDir dir("calibration");
  const auto path = dir.path() / "broken.json";
  std::ofstream(path) << "{ not json";
  EXPECT_THAT([&] { load_calibration_file(path); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("not valid JSON")));
  EXPECT_THROW(load_calibration_file(dir.path() / "missing.json"), InputError);
}

}  // namespace
}  // namespace librarian::hal
