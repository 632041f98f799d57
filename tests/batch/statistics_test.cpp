#include "librarian/batch/statistics.h"

#include <gtest/gtest.h>

#include "librarian/common/error.h"

namespace librarian::batch {
namespace {

TEST(StatisticsTest, TheNormalQuantilesAreTheTabulatedOnes) {
  EXPECT_NEAR(normal_quantile_two_sided(0.95), 1.959964, 1e-6);
  EXPECT_NEAR(normal_quantile_two_sided(0.99), 2.575829, 1e-6);
  EXPECT_NEAR(normal_quantile_two_sided(0.6826894921), 1.0, 1e-6);
  EXPECT_THROW(normal_quantile_two_sided(1.0), InputError);
  EXPECT_THROW(normal_quantile_two_sided(0.0), InputError);
}

TEST(StatisticsTest, WilsonIntervalsMatchTheTextbook) {
  // Agresti and Coull's example values (95%): 0 of 10, 10 of 10, 5 of 10
  const RateInterval none = wilson_interval(0, 10);
  EXPECT_DOUBLE_EQ(none.low, 0.0);
  EXPECT_NEAR(none.high, 0.2775, 1e-4);
  const RateInterval all = wilson_interval(10, 10);
  EXPECT_NEAR(all.low, 0.7225, 1e-4);
  EXPECT_DOUBLE_EQ(all.high, 1.0);
  const RateInterval half = wilson_interval(5, 10);
  EXPECT_NEAR(half.low, 0.2366, 1e-4);
  EXPECT_NEAR(half.high, 0.7634, 1e-4);
  // more trials, a narrower interval around the same rate
  EXPECT_LT(wilson_interval(50, 100).high - wilson_interval(50, 100).low, half.high - half.low);
  EXPECT_DOUBLE_EQ(wilson_interval(0, 0).low, 0.0);
  EXPECT_DOUBLE_EQ(wilson_interval(0, 0).high, 1.0);
  EXPECT_THROW(wilson_interval(11, 10), InputError);
  EXPECT_THROW(wilson_interval(-1, 10), InputError);
}

TEST(StatisticsTest, TheBinomialTailSumsTheTerms) {
  EXPECT_NEAR(binomial_lower_tail(0, 10, 0.5), 1.0 / 1024.0, 1e-12);
  EXPECT_NEAR(binomial_lower_tail(5, 10, 0.5), 638.0 / 1024.0, 1e-12);
  EXPECT_DOUBLE_EQ(binomial_lower_tail(10, 10, 0.3), 1.0);
  EXPECT_DOUBLE_EQ(binomial_lower_tail(-1, 10, 0.3), 0.0);
  EXPECT_DOUBLE_EQ(binomial_lower_tail(3, 10, 1.0), 0.0);
  // thousands of trials without overflow: the mean's tail is about a half
  EXPECT_NEAR(binomial_lower_tail(5000, 10000, 0.5), 0.504, 1e-3);
  EXPECT_THROW(binomial_lower_tail(1, 10, 1.5), InputError);
  EXPECT_THROW(binomial_lower_tail(1, -1, 0.5), InputError);
}

TEST(StatisticsTest, ADropMustBeMoreThanChanceForTheEpisodeCount) {
  // against a baseline of 0.9: 8 of 10 is chance (P = 0.26), 5 of 10 is not (P = 0.0016)
  EXPECT_FALSE(is_significant_drop(8, 10, 0.9));
  EXPECT_TRUE(is_significant_drop(5, 10, 0.9));
  // against 0.95, 17 of 20 is chance (P = 0.075); 0.8 is not, over 20 (P = 0.016) or 100
  EXPECT_FALSE(is_significant_drop(17, 20, 0.95));
  EXPECT_TRUE(is_significant_drop(16, 20, 0.95));
  EXPECT_TRUE(is_significant_drop(80, 100, 0.95));
  // at or above the baseline never is
  EXPECT_FALSE(is_significant_drop(10, 10, 0.9));
  EXPECT_FALSE(is_significant_drop(9, 10, 0.9));
  EXPECT_FALSE(is_significant_drop(0, 0, 0.9));
  EXPECT_THROW(is_significant_drop(1, 10, 0.9, 0.0), InputError);
}

}  // namespace
}  // namespace librarian::batch
