#include "librarian/controllers/low_pass_filter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "librarian/common/error.h"

namespace librarian::controllers {
namespace {

constexpr double kPeriod = 0.002;
constexpr double kCutoff = 15.0;

// steady-state amplitude of the filter's response to a unit sine at `frequency`: run in, then
// project the output on sin and cos over whole periods
double sine_gain(double frequency, int periods) {
  LowPassFilter filter(kCutoff, kPeriod);
  const double w = 2.0 * std::numbers::pi * frequency;
  const int run_in = 2000;  // 4 s, far longer than the filter's memory
  const auto samples = static_cast<int>(std::lround(periods / (frequency * kPeriod)));
  for (int n = 0; n < run_in; ++n) filter.update(std::sin(w * n * kPeriod));
  double s = 0.0;
  double c = 0.0;
  for (int n = run_in; n < run_in + samples; ++n) {
    const double y = filter.update(std::sin(w * n * kPeriod));
    s += y * std::sin(w * n * kPeriod);
    c += y * std::cos(w * n * kPeriod);
  }
  return 2.0 / samples * std::hypot(s, c);
}

TEST(LowPassFilterTest, PassesAConstantWithGainOne) {
  LowPassFilter filter(kCutoff, kPeriod);
  double y = 0.0;
  for (int n = 0; n < 1000; ++n) y = filter.update(3.5);
  EXPECT_NEAR(y, 3.5, 1e-12);
  EXPECT_EQ(filter.output(), y);
}

TEST(LowPassFilterTest, IsThreeDecibelsDownAtTheCutoff) {
  // 15 Hz at 500 Hz: 3 periods are exactly 100 samples
  EXPECT_NEAR(sine_gain(kCutoff, 3), std::sqrt(0.5), 1e-3);
  // a Butterworth is flat below and rolls off at 40 dB/decade above
  EXPECT_NEAR(sine_gain(1.0, 1), 1.0, 1e-3);
  EXPECT_LT(sine_gain(100.0, 10), 0.03);
}

TEST(LowPassFilterTest, StepResponseSettlesWithTheButterworthOvershoot) {
  LowPassFilter filter(kCutoff, kPeriod);
  double peak = 0.0;
  double settled_at = -1.0;
  for (int n = 0; n < 500; ++n) {
    const double y = filter.update(1.0);
    peak = std::max(peak, y);
    if (std::abs(y - 1.0) > 0.01)
      settled_at = -1.0;
    else if (settled_at < 0.0)
      settled_at = n * kPeriod;
  }
  EXPECT_GT(peak, 1.02);  // a second-order Butterworth overshoots about 4 %
  EXPECT_LT(peak, 1.06);
  EXPECT_GT(settled_at, 0.0);
  EXPECT_LT(settled_at, 0.1);  // within 1 % in about 4.6 / (zeta w_c), 70 ms at 15 Hz
  EXPECT_NEAR(filter.output(), 1.0, 1e-9);
}

TEST(LowPassFilterTest, IsDeterministicAndResets) {
  LowPassFilter a(kCutoff, kPeriod);
  LowPassFilter b(kCutoff, kPeriod);
  std::vector<double> first;
  for (int n = 0; n < 300; ++n) first.push_back(a.update(std::sin(0.37 * n) + 0.1 * n));
  for (int n = 0; n < 300; ++n) EXPECT_EQ(b.update(std::sin(0.37 * n) + 0.1 * n), first[static_cast<size_t>(n)]);
  a.reset();
  for (int n = 0; n < 300; ++n) EXPECT_EQ(a.update(std::sin(0.37 * n) + 0.1 * n), first[static_cast<size_t>(n)]);
}

TEST(LowPassFilterTest, ResetToAValueStartsAtRestThere) {
  LowPassFilter filter(kCutoff, kPeriod);
  filter.reset(-2.0);
  EXPECT_EQ(filter.output(), -2.0);
  for (int n = 0; n < 50; ++n) EXPECT_NEAR(filter.update(-2.0), -2.0, 1e-12);
}

TEST(LowPassFilterTest, RejectsBadSettings) {
  EXPECT_THROW(LowPassFilter(15.0, 0.0), InputError);
  EXPECT_THROW(LowPassFilter(15.0, -0.002), InputError);
  EXPECT_THROW(LowPassFilter(250.0, 0.002), InputError);  // at Nyquist
  EXPECT_THROW(LowPassFilter(300.0, 0.002), InputError);
  EXPECT_THROW(LowPassFilter(0.0, 0.002), InputError);
  EXPECT_THROW(LowPassFilter(std::nan(""), 0.002), InputError);
  EXPECT_NO_THROW(LowPassFilter(249.0, 0.002));
}

}  // namespace
}  // namespace librarian::controllers
