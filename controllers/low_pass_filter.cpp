#include "librarian/controllers/low_pass_filter.h"

#include <cmath>
#include <numbers>
#include <string>

#include "librarian/common/error.h"

namespace librarian::controllers {

LowPassFilter::LowPassFilter(double cutoff_frequency, double sample_period)
    : cutoff_frequency_(cutoff_frequency), sample_period_(sample_period) {
  if (!(sample_period > 0.0) || !std::isfinite(sample_period)) {
    throw InputError("low-pass filter: the sample period must be positive, got " + std::to_string(sample_period));
  }
  const double nyquist = 0.5 / sample_period;
  if (!(cutoff_frequency > 0.0) || !(cutoff_frequency < nyquist)) {
    throw InputError("low-pass filter: the cutoff must be between 0 and the Nyquist frequency " +
                     std::to_string(nyquist) + " Hz, got " + std::to_string(cutoff_frequency));
  }
  // bilinear transform of 1 / (s^2 + sqrt(2) s + 1), prewarped: k = tan(pi fc T)
  const double k = std::tan(std::numbers::pi * cutoff_frequency * sample_period);
  const double k2 = k * k;
  const double norm = 1.0 / (1.0 + std::numbers::sqrt2 * k + k2);
  b0_ = k2 * norm;
  b1_ = 2.0 * b0_;
  b2_ = b0_;
  a1_ = 2.0 * (k2 - 1.0) * norm;
  a2_ = (1.0 - std::numbers::sqrt2 * k + k2) * norm;
}

double LowPassFilter::update(double input) {
  output_ = b0_ * input + z1_;
  z1_ = b1_ * input - a1_ * output_ + z2_;
  z2_ = b2_ * input - a2_ * output_;
  return output_;
}

void LowPassFilter::reset(double value) {
  // the state a constant input `value` leaves behind (the DC gain is 1)
  output_ = value;
  z2_ = (b2_ - a2_) * value;
  z1_ = (b1_ - a1_) * value + z2_;
}

}  // namespace librarian::controllers
