#pragma once
/// @file
/// The statistics of success rates over a batch's episodes: confidence intervals for a rate
/// and the test of whether a rate has dropped below a baseline's.

namespace librarian::batch {

/// A closed interval [low, high] of a rate, within [0, 1].
struct RateInterval {
  double low = 0.0;
  double high = 1.0;
};

/// Wilson's score interval of a rate from `successes` of `trials` at `confidence` (two-sided;
/// 0.95: the 95% interval). With no trials, [0, 1].
/// @throws InputError for successes outside [0, trials] or confidence outside (0, 1).
RateInterval wilson_interval(int successes, int trials, double confidence = 0.95);

/// P(X <= k) for X ~ Binomial(n, p): the chance that `n` episodes of a rate `p` give `k` or
/// fewer successes. @throws InputError for n < 0 or p outside [0, 1].
double binomial_lower_tail(int k, int n, double p);

/// The one-sided p-value of Fisher's exact test that a rate of `successes` of `trials` is
/// lower than a baseline's `baseline_successes` of `baseline_trials`, both samples: the
/// chance, given the margins, that the first sample holds `successes` or fewer.
/// @throws InputError for counts outside [0, trials].
double fisher_drop_p(int successes, int trials, int baseline_successes, int baseline_trials);

/// The one-sided p-value of the exact McNemar test on paired outcomes (the same episodes run
/// twice): of the episodes that changed, `lost` went from success to failure and `gained` the
/// other way; the chance of `lost` or more of `lost + gained` with even odds.
/// @throws InputError for negative counts.
double mcnemar_drop_p(int lost, int gained);

/// The two-sided standard normal quantile for `confidence` (0.95: 1.96).
/// @throws InputError for confidence outside (0, 1).
double normal_quantile_two_sided(double confidence);

}  // namespace librarian::batch
