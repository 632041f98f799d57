#include "librarian/batch/statistics.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "librarian/common/error.h"

namespace librarian::batch {
namespace {

void check_unit(double value, const std::string& name, bool open) {
  const bool inside = open ? (value > 0.0 && value < 1.0) : (value >= 0.0 && value <= 1.0);
  if (!inside) {
    throw InputError(name + " " + std::to_string(value) + " must be in " + (open ? "(0, 1)" : "[0, 1]"));
  }
}

// the standard normal's upper-tail quantile: x with P(Z > x) = tail, by bisection on erfc
// (the tail falls as x grows; 200 halvings of [-40, 40] reach the double's resolution)
double upper_quantile(double tail) {
  double low = -40.0, high = 40.0;
  for (int i = 0; i < 200 && high - low > 1e-15; ++i) {
    const double middle = 0.5 * (low + high);
    if (0.5 * std::erfc(middle / std::sqrt(2.0)) > tail) {
      low = middle;
    } else {
      high = middle;
    }
  }
  return 0.5 * (low + high);
}

}  // namespace

double normal_quantile_two_sided(double confidence) {
  check_unit(confidence, "confidence", true);
  return upper_quantile(0.5 * (1.0 - confidence));
}

RateInterval wilson_interval(int successes, int trials, double confidence) {
  check_unit(confidence, "confidence", true);
  if (trials < 0 || successes < 0 || successes > trials) {
    throw InputError("a rate of " + std::to_string(successes) + " successes in " + std::to_string(trials) + " trials");
  }
  if (trials == 0) return {};
  const double z = normal_quantile_two_sided(confidence);
  const double n = trials, p = successes / n, z2 = z * z;
  const double centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
  const double half = z / (1.0 + z2 / n) * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n));
  // the bounds at 0 and n successes are exactly 0 and 1 (not a rounding error away)
  return {successes == 0 ? 0.0 : std::max(0.0, centre - half),
          successes == trials ? 1.0 : std::min(1.0, centre + half)};
}

double binomial_lower_tail(int k, int n, double p) {
  if (n < 0) throw InputError("a binomial of " + std::to_string(n) + " trials");
  check_unit(p, "a binomial's rate", false);
  if (k < 0) return 0.0;
  if (k >= n) return 1.0;
  if (p == 0.0) return 1.0;
  if (p == 1.0) return 0.0;
  // the terms in logs: n up to many thousands without overflow
  double sum = 0.0;
  for (int i = 0; i <= k; ++i) {
    const double log_term = std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) + i * std::log(p) +
                            (n - i) * std::log1p(-p);
    sum += std::exp(log_term);
  }
  return std::min(1.0, sum);
}

double fisher_drop_p(int successes, int trials, int baseline_successes, int baseline_trials) {
  for (const auto& [k, n] : {std::pair{successes, trials}, std::pair{baseline_successes, baseline_trials}}) {
    if (n < 0 || k < 0 || k > n)
      throw InputError("a rate of " + std::to_string(k) + " successes in " + std::to_string(n) + " trials");
  }
  // the first sample's successes, given both margins, are hypergeometric
  const int all = trials + baseline_trials, succeeded = successes + baseline_successes;
  const auto log_choose = [](int n, int k) {
    return std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0);
  };
  double p = 0.0;
  for (int i = std::max(0, trials - (all - succeeded)); i <= successes; ++i) {
    p += std::exp(log_choose(succeeded, i) + log_choose(all - succeeded, trials - i) - log_choose(all, trials));
  }
  return std::min(1.0, p);
}

double mcnemar_drop_p(int lost, int gained) {
  if (lost < 0 || gained < 0) throw InputError("McNemar's test of negative counts");
  // P(X >= lost) for X ~ Binomial(lost + gained, 1/2) is P(X <= gained) by symmetry
  return binomial_lower_tail(gained, lost + gained, 0.5);
}

}  // namespace librarian::batch
