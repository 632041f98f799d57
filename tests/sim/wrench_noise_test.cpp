#include "librarian/sim/wrench_noise.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "librarian/common/error.h"

namespace librarian::sim {
namespace {

using ::testing::HasSubstr;

scene::WristSensorSettings no_errors() {
  scene::WristSensorSettings s;
  s.force_noise = s.torque_noise = 0.0;
  s.force_bias = s.torque_bias = 0.0;
  s.force_drift = s.torque_drift = 0.0;
  return s;
}

RawWrench wrench(const Eigen::Vector3d& force, const Eigen::Vector3d& torque) {
  RawWrench w;
  w.force = force;
  w.torque = torque;
  return w;
}

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
const RawWrench kTruth = wrench({1.5, -20.0, 9.81}, {0.3, -0.02, 1.1});

// mean and sample standard deviation of every axis of every sample, pooled
struct Spread {
  double mean = 0.0;
  double deviation = 0.0;
};

Spread spread_of(const std::vector<double>& values) {
  double sum = 0.0;
  for (double v : values) sum += v;
  Spread s;
  s.mean = sum / static_cast<double>(values.size());
  double squares = 0.0;
  for (double v : values) squares += (v - s.mean) * (v - s.mean);
  s.deviation = std::sqrt(squares / static_cast<double>(values.size() - 1));
  return s;
}

TEST(WrenchNoiseTest, SameSeedGivesTheSameReadingsAndOtherSeedsDiffer) {
  const scene::WristSensorSettings settings;  // the JR3-class defaults
  WrenchNoise a(settings, 42), b(settings, 42), c(settings, 43);
  int differing = 0;
  for (int i = 0; i < 1000; ++i) {
    const double t = 0.002 * i;
    const RawWrench ra = a.apply(kTruth, t), rb = b.apply(kTruth, t), rc = c.apply(kTruth, t);
    EXPECT_EQ(ra.force, rb.force);
    EXPECT_EQ(ra.torque, rb.torque);
    if (ra.force != rc.force && ra.torque != rc.torque) ++differing;
  }
  EXPECT_EQ(differing, 1000);
  EXPECT_NE(a.bias().force, c.bias().force);
}

TEST(WrenchNoiseTest, WhiteNoiseHasTheSetDeviation) {
  scene::WristSensorSettings settings = no_errors();
  settings.force_noise = 0.05;
  settings.torque_noise = 0.003;
  WrenchNoise noise(settings, 7);
  std::vector<double> force, torque;
  constexpr int kSamples = 20000;
  for (int i = 0; i < kSamples; ++i) {
    const RawWrench r = noise.apply(kTruth, 0.002 * i);
    for (int k = 0; k < 3; ++k) {
      force.push_back(r.force[k] - kTruth.force[k]);
      torque.push_back(r.torque[k] - kTruth.torque[k]);
    }
  }
  // 60000 samples: the deviation's relative standard error is 0.3 %, the mean's 0.4 % of sigma
  const Spread f = spread_of(force), m = spread_of(torque);
  EXPECT_NEAR(f.deviation, 0.05, 0.05 * 0.03);
  EXPECT_NEAR(m.deviation, 0.003, 0.003 * 0.03);
  EXPECT_NEAR(f.mean, 0.0, 0.05 * 0.02);
  EXPECT_NEAR(m.mean, 0.0, 0.003 * 0.02);
}

TEST(WrenchNoiseTest, BiasIsConstantAndWithinItsBound) {
  scene::WristSensorSettings settings = no_errors();
  settings.force_bias = 2.0;
  settings.torque_bias = 0.12;
  std::vector<double> force;
  double largest = 0.0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    WrenchNoise noise(settings, seed);
    const RawWrench first = noise.apply(kTruth, 0.0);
    const Eigen::Vector3d bias = first.force - kTruth.force;
    EXPECT_LE(bias.cwiseAbs().maxCoeff(), 2.0 + 1e-12);  // the subtraction's rounding
    EXPECT_LE((first.torque - kTruth.torque).cwiseAbs().maxCoeff(), 0.12 + 1e-12);
    EXPECT_NEAR((bias - noise.bias().force).norm(), 0.0, 1e-12);
    for (int i = 1; i < 50; ++i) {  // noise and drift are zero: every reading is the first
      const RawWrench later = noise.apply(kTruth, 0.01 * i);
      EXPECT_EQ(later.force, first.force);
      EXPECT_EQ(later.torque, first.torque);
    }
    for (int k = 0; k < 3; ++k) force.push_back(bias[k]);
    largest = std::max(largest, bias.cwiseAbs().maxCoeff());
  }
  // uniform in +-2 N: 600 draws reach past 1.9 N and average near zero (sigma 0.047 N)
  EXPECT_GT(largest, 1.9);
  EXPECT_NEAR(spread_of(force).mean, 0.0, 0.25);
  EXPECT_NEAR(spread_of(force).deviation, 2.0 / std::sqrt(3.0), 0.1);
}

TEST(WrenchNoiseTest, DriftVarianceGrowsLinearlyWithTime) {
  scene::WristSensorSettings settings = no_errors();
  settings.force_drift = 0.5;
  settings.torque_drift = 0.02;
  // many independent sensors, each read at 100 Hz for 4 s; the walk's variance at t is drift^2 t
  constexpr int kSensors = 1000;
  const std::vector<int> checkpoints{25, 100, 400};  // steps: 0.25 s, 1 s, 4 s
  std::vector<std::vector<double>> force(checkpoints.size()), torque(checkpoints.size());
  for (int n = 0; n < kSensors; ++n) {
    WrenchNoise noise(settings, 1000 + static_cast<std::uint64_t>(n));
    noise.apply(kTruth, 0.0);
    for (int step = 1; step <= checkpoints.back(); ++step) {
      const RawWrench r = noise.apply(kTruth, 0.01 * step);
      for (size_t c = 0; c < checkpoints.size(); ++c) {
        if (step != checkpoints[c]) continue;
        for (int k = 0; k < 3; ++k) {
          force[c].push_back(r.force[k] - kTruth.force[k]);
          torque[c].push_back(r.torque[k] - kTruth.torque[k]);
        }
      }
    }
  }
  // 3000 samples per checkpoint: the variance's relative standard error is 2.6 %; allow 12 %
  for (size_t c = 0; c < checkpoints.size(); ++c) {
    const double t = 0.01 * checkpoints[c];
    const double force_variance = std::pow(spread_of(force[c]).deviation, 2);
    const double torque_variance = std::pow(spread_of(torque[c]).deviation, 2);
    EXPECT_NEAR(force_variance / t, 0.5 * 0.5, 0.25 * 0.12) << "at t = " << t;
    EXPECT_NEAR(torque_variance / t, 0.02 * 0.02, 0.0004 * 0.12) << "at t = " << t;
  }
}

TEST(WrenchNoiseTest, NoDriftWhenNoTimePasses) {
  scene::WristSensorSettings settings = no_errors();
  settings.force_drift = 1.0;
  settings.torque_drift = 1.0;
  WrenchNoise noise(settings, 3);
  for (int i = 0; i < 100; ++i) {
    const RawWrench r = noise.apply(kTruth, 5.0);
    EXPECT_EQ(r.force, kTruth.force);
    EXPECT_EQ(r.torque, kTruth.torque);
  }
  noise.apply(kTruth, 4.0);  // an earlier time counts as none passed
  EXPECT_EQ(noise.drift().force, Eigen::Vector3d::Zero());
  noise.apply(kTruth, 6.0);
  EXPECT_GT(noise.drift().force.norm(), 0.0);
  EXPECT_GT(noise.drift().torque.norm(), 0.0);
}

TEST(WrenchNoiseTest, ReadingsSaturateAtTheRange) {
  const scene::WristSensorSettings exact = no_errors();
  WrenchNoise noise(exact, 1);
  const RawWrench r = noise.apply(wrench({500.0, -250.0, 199.0}, {-40.0, 12.5, 3.0}), 0.0);
  EXPECT_EQ(r.force, Eigen::Vector3d(200.0, -200.0, 199.0));
  EXPECT_EQ(r.torque, Eigen::Vector3d(-12.0, 12.0, 3.0));

  scene::WristSensorSettings noisy;  // the defaults, with a smaller range
  noisy.force_range = 50.0;
  noisy.torque_range = 2.0;
  WrenchNoise saturating(noisy, 2);
  for (int i = 0; i < 200; ++i) {
    const RawWrench s = saturating.apply(wrench({49.99, -60.0, 0.0}, {1.999, -5.0, 0.0}), 0.002 * i);
    EXPECT_LE(s.force.cwiseAbs().maxCoeff(), 50.0);
    EXPECT_LE(s.torque.cwiseAbs().maxCoeff(), 2.0);
    EXPECT_EQ(s.force[1], -50.0);
    EXPECT_EQ(s.torque[1], -2.0);
  }
}

TEST(WrenchNoiseTest, ZeroSettingsReturnTheTruthExactly) {
  WrenchNoise noise(no_errors(), 9);
  for (int i = 0; i < 100; ++i) {
    const RawWrench r = noise.apply(kTruth, 0.002 * i);
    EXPECT_EQ(r.force, kTruth.force);
    EXPECT_EQ(r.torque, kTruth.torque);
  }
}

TEST(WrenchNoiseTest, InvalidSettingsThrowNamingTheSetting) {
  const auto error_of = [](auto change) -> std::string {
    scene::WristSensorSettings s;
    change(s);
    try {
      WrenchNoise noise(s, 1);
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  };
  EXPECT_THAT(error_of([](auto& s) { s.force_noise = -0.1; }), HasSubstr("force_noise"));
  EXPECT_THAT(error_of([](auto& s) { s.torque_noise = kNan; }), HasSubstr("torque_noise"));
  EXPECT_THAT(error_of([](auto& s) { s.force_bias = -1.0; }), HasSubstr("force_bias"));
  EXPECT_THAT(error_of([](auto& s) { s.torque_bias = kInf; }), HasSubstr("torque_bias"));
  EXPECT_THAT(error_of([](auto& s) { s.force_drift = -kInf; }), HasSubstr("force_drift"));
  EXPECT_THAT(error_of([](auto& s) { s.torque_drift = -1e-9; }), HasSubstr("torque_drift"));
  EXPECT_THAT(error_of([](auto& s) { s.force_range = 0.0; }), HasSubstr("force_range"));
  EXPECT_THAT(error_of([](auto& s) { s.torque_range = kInf; }), HasSubstr("torque_range"));
  EXPECT_EQ(error_of([](auto&) {}), "(no error)");
}

}  // namespace
}  // namespace librarian::sim
