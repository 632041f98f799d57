#include "librarian/sim/odometry_errors.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "librarian/common/error.h"

namespace librarian::sim {
namespace {

using ::testing::HasSubstr;

scene::OdometryErrors no_errors() {
  scene::OdometryErrors e;
  e.scale = e.position_walk = e.yaw_walk = 0.0;
  return e;
}

// drives `model` from `start` along a straight line `length` m in its heading, in 1 mm
// steps (as a 500 Hz loop reads a slow base), turning by `turn` rad on the way
Eigen::Vector3d drive(OdometryModel& model, const Eigen::Vector3d& start, double length, double turn = 0.0) {
  const int steps = static_cast<int>(std::round(length / 0.001));
  Eigen::Vector3d read = Eigen::Vector3d::Zero();
  for (int i = 1; i <= steps; ++i) {
    const double s = static_cast<double>(i) / steps;
    const double yaw = start[2] + s * turn;
    read = model.read({start[0] + s * length * std::cos(start[2]), start[1] + s * length * std::sin(start[2]), yaw});
  }
  return read;
}

TEST(OdometryErrorsTest, WithoutErrorsItReadsTheTruthFromWhereItWasToldItStands) {
  OdometryModel model(no_errors(), 1);
  model.reset({1.0, 2.0, 0.5}, {1.0, 2.0, 0.5});
  const Eigen::Vector3d read = drive(model, {1.0, 2.0, 0.5}, 1.0, 0.3);
  EXPECT_NEAR(read[0], 1.0 + std::cos(0.5), 1e-9);
  EXPECT_NEAR(read[1], 2.0 + std::sin(0.5), 1e-9);
  EXPECT_NEAR(read[2], 0.8, 1e-9);
  // believing itself 3 cm and 3 degrees off, it carries the same motion from there
  model.reset({0.0, 0.0, 0.0}, {0.03, 0.0, 0.05});
  EXPECT_TRUE(model.read({0.0, 0.0, 0.0}).isApprox(Eigen::Vector3d(0.03, 0.0, 0.05)));
  const Eigen::Vector3d moved = drive(model, {0.0, 0.0, 0.0}, 1.0);
  EXPECT_NEAR(moved[0], 0.03 + std::cos(0.05), 1e-9);
  EXPECT_NEAR(moved[1], std::sin(0.05), 1e-9);
  EXPECT_NEAR(moved[2], 0.05, 1e-12);
  EXPECT_EQ(model.twist({0.2, -0.1, 0.3}), Eigen::Vector3d(0.2, -0.1, 0.3));
}

// over many seeds, a metre forward: the scale error and the walk add up as set
TEST(OdometryErrorsTest, AMetresErrorsSpreadAsSet) {
  scene::OdometryErrors errors;  // the defaults
  std::vector<double> along, across;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    OdometryModel model(errors, seed);
    model.reset(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    const Eigen::Vector3d read = drive(model, Eigen::Vector3d::Zero(), 1.0);
    along.push_back(read[0] - 1.0);
    across.push_back(read[1]);
    EXPECT_NEAR(model.twist({1.0, 0.0, 0.0})[0], model.scale()[0], 1e-12);
  }
  const auto rms = [](const std::vector<double>& v) {
    double sum = 0.0;
    for (double x : v) sum += x * x;
    return std::sqrt(sum / static_cast<double>(v.size()));
  };
  // along: the scale error (1 cm) and the walk (3 mm); across: the walk and the heading's
  // walk carried over the metre, about yaw_walk / sqrt(3) m
  const double expected_along = std::hypot(errors.scale, errors.position_walk);
  const double expected_across = std::hypot(errors.position_walk, errors.yaw_walk / std::sqrt(3.0));
  EXPECT_NEAR(rms(along), expected_along, 0.15 * expected_along);
  EXPECT_NEAR(rms(across), expected_across, 0.2 * expected_across);
}

TEST(OdometryErrorsTest, TheSameSeedReadsTheSameAndAStillBaseDoesNotDrift) {
  const scene::OdometryErrors errors;
  OdometryModel a(errors, 3), b(errors, 3);
  a.reset(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  b.reset(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  EXPECT_EQ(drive(a, Eigen::Vector3d::Zero(), 0.5, 0.2), drive(b, Eigen::Vector3d::Zero(), 0.5, 0.2));
  const Eigen::Vector3d here = a.read({0.5, 0.0, 0.2});
  for (int i = 0; i < 1000; ++i) EXPECT_EQ(a.read({0.5, 0.0, 0.2}), here);
}

TEST(OdometryErrorsTest, BadSettingsAreNamed) {
  scene::OdometryErrors errors;
  errors.position_walk = -0.1;
  EXPECT_THAT([&] { OdometryModel(errors, 1); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("robot.odometry.position_walk")));
}

}  // namespace
}  // namespace librarian::sim
