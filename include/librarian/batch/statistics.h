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

/// Whether `successes` of `trials` is a drop from `baseline_rate` that chance does not
/// explain: the one-sided exact binomial test, P(X <= successes | trials, baseline_rate) <
/// `significance`. A rate at or above the baseline's is never a drop; with few episodes only a
/// large drop is one (5 of 10 against 0.9 is, 8 of 10 is not, at 0.05).
/// @throws InputError as binomial_lower_tail, and for significance outside (0, 1).
bool is_significant_drop(int successes, int trials, double baseline_rate, double significance = 0.05);

/// The two-sided standard normal quantile for `confidence` (0.95: 1.96).
/// @throws InputError for confidence outside (0, 1).
double normal_quantile_two_sided(double confidence);

}  // namespace librarian::batch
