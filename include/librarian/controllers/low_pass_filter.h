#pragma once
/// @file
/// A second-order Butterworth low-pass filter for one sampled signal.

namespace librarian::controllers {

/// Second-order Butterworth low-pass filter, discretised with the bilinear transform and
/// prewarped so that the gain is exactly -3 dB at the cutoff. It runs as a biquad in
/// transposed direct form II: two numbers of state, no allocation, deterministic.
class LowPassFilter {
 public:
  /// @throws InputError when `sample_period` is not positive or `cutoff_frequency` is not
  /// between 0 and the Nyquist frequency (1 / (2 sample_period)), both excluded.
  LowPassFilter(double cutoff_frequency, double sample_period);

  /// Filters one sample and returns the output.
  double update(double input);
  /// Puts the filter at rest at `value`: from then on a constant input `value` gives `value`.
  void reset(double value = 0.0);
  /// Last output (the reset value before any update).
  double output() const { return output_; }

  double cutoff_frequency() const { return cutoff_frequency_; }
  double sample_period() const { return sample_period_; }

 private:
  double cutoff_frequency_;
  double sample_period_;
  // y[n] = b0 x[n] + b1 x[n-1] + b2 x[n-2] - a1 y[n-1] - a2 y[n-2]
  double b0_ = 0.0, b1_ = 0.0, b2_ = 0.0, a1_ = 0.0, a2_ = 0.0;
  double z1_ = 0.0, z2_ = 0.0;
  double output_ = 0.0;
};

}  // namespace librarian::controllers
