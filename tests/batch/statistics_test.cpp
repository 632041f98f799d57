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

TEST(StatisticsTest, FishersTestWeighsADropByBothSamples) {
  // the hypergeometric tails, as R's fisher.test(alternative = "less") gives them
  EXPECT_NEAR(fisher_drop_p(5, 10, 9, 10), 0.070433, 1e-6);
  EXPECT_NEAR(fisher_drop_p(10, 20, 18, 20), 0.006907, 1e-6);
  EXPECT_NEAR(fisher_drop_p(54, 105, 67, 105), 0.0468, 1e-4);
  EXPECT_NEAR(fisher_drop_p(55, 105, 67, 105), 0.0619, 1e-4);
  // one failure against a perfect baseline of 21 is chance
  EXPECT_NEAR(fisher_drop_p(20, 21, 21, 21), 0.5, 1e-12);
  EXPECT_NEAR(fisher_drop_p(10, 10, 9, 10), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(fisher_drop_p(0, 0, 9, 10), 1.0);
  EXPECT_THROW(fisher_drop_p(11, 10, 9, 10), InputError);
}

TEST(StatisticsTest, McNemarsTestCountsOnlyTheEpisodesThatChanged) {
  EXPECT_DOUBLE_EQ(mcnemar_drop_p(5, 0), 1.0 / 32.0);  // five lost, none gained: a regression at 0.05
  EXPECT_DOUBLE_EQ(mcnemar_drop_p(5, 1), 7.0 / 64.0);  // one gained back: chance
  EXPECT_DOUBLE_EQ(mcnemar_drop_p(0, 3), 1.0);
  EXPECT_DOUBLE_EQ(mcnemar_drop_p(0, 0), 1.0);
  EXPECT_THROW(mcnemar_drop_p(-1, 0), InputError);
}

}  // namespace
}  // namespace librarian::batch
