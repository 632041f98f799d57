#include "librarian/vision/reading_confidence.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "librarian/common/error.h"
#include "librarian/vision/label_reader.h"

namespace librarian::vision {
namespace {

TEST(ReadingConfidenceTest, TermsAreBoundedAndNamedInOrder) {
  ReadingEvidence e;
  e.engine_confidence = 1.4;
  e.least_character_confidence = -0.2;
  e.repair_cost = 9.0;
  e.readings_taken = 4;
  e.readings_agreeing = 3;
  e.text_height = 0.0;
  e.catalog_matched = false;
  e.catalog_cost = 3.0;
  const auto terms = confidence_terms(e);
  EXPECT_THAT(terms, ::testing::ElementsAre(1.0, 1.0, 0.0, 6.0, 0.75, 0.25, 0.0, 0.0, 0.0));
  e.catalog_matched = true;
  e.text_height = std::exp(2.0);
  EXPECT_DOUBLE_EQ(confidence_terms(e)[6], 2.0);
  EXPECT_DOUBLE_EQ(confidence_terms(e)[8], 3.0);
  // no reading taken counts as one
  e.readings_taken = 0;
  e.readings_agreeing = 0;
  EXPECT_DOUBLE_EQ(confidence_terms(e)[5], 1.0);
}

// readings drawn from a known logistic law: the fit finds the law back, and its
// probabilities are calibrated (the share right of each band near its mean probability)
TEST(ReadingConfidenceTest, TheFitFindsAKnownLawAndIsCalibrated) {
  ConfidenceModel law;
  law.weights = {-6.0, 3.0, 2.0, -0.8, 4.0, 0.0, 0.0, 0.0, 0.0};
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<ScoredEvidence> samples;
  for (int i = 0; i < 10000; ++i) {
    ScoredEvidence s;
    s.evidence.engine_confidence = unit(rng);
    s.evidence.least_character_confidence = unit(rng);
    s.evidence.repair_cost = 3.0 * unit(rng);
    s.evidence.readings_taken = 1 + static_cast<int>(rng() % 9);
    s.evidence.readings_agreeing = static_cast<int>(rng() % (s.evidence.readings_taken + 1));
    s.evidence.text_height = 8.0 + 20.0 * unit(rng);
    s.right = unit(rng) < law.probability(s.evidence);
    samples.push_back(s);
  }
  const ConfidenceModel fitted = fit_confidence_model(samples, 0.0);
  double difference = 0.0;
  for (const ScoredEvidence& s : samples)
    difference += std::abs(fitted.probability(s.evidence) - law.probability(s.evidence));
  EXPECT_LT(difference / samples.size(), 0.02);
  EXPECT_NEAR(fitted.weights[4], law.weights[4], 0.5);  // the agreement's weight
  for (double low : {0.2, 0.5, 0.7}) {
    double probability = 0.0;
    int n = 0, right = 0;
    for (const ScoredEvidence& s : samples) {
      const double p = fitted.probability(s.evidence);
      if (p < low || p >= low + 0.1) continue;
      probability += p;
      ++n;
      right += s.right;
    }
    ASSERT_GT(n, 100);
    EXPECT_NEAR(static_cast<double>(right) / n, probability / n, 0.05) << "band " << low;
  }
}

TEST(ReadingConfidenceTest, AllRightStillFitsAndBadInputIsRefused) {
  std::vector<ScoredEvidence> all_right(50);
  for (ScoredEvidence& s : all_right) {
    s.right = true;
    s.evidence.engine_confidence = 0.9;
  }
  const ConfidenceModel model = fit_confidence_model(all_right);
  for (double w : model.weights) EXPECT_TRUE(std::isfinite(w));
  EXPECT_GT(model.probability(all_right.front().evidence), 0.9);
  EXPECT_THROW(fit_confidence_model({}), InputError);
  EXPECT_THROW(fit_confidence_model(all_right, -1.0), InputError);
}

TEST(ReadingConfidenceTest, TheReadingsEvidenceIsWhatTheReaderFound) {
  LabelReading reading;
  reading.engine_confidence = 0.7;
  reading.least_character_confidence = 0.4;
  reading.repair_cost = 1.5;
  reading.readings_taken = 3;
  reading.readings_agreeing = 2;
  reading.text_height = 12.0;
  reading.catalog_entry = "QA76.73 .C15 1995";
  reading.catalog_cost = 0.5;
  const ReadingEvidence e = evidence_of(reading);
  EXPECT_EQ(e.engine_confidence, 0.7);
  EXPECT_EQ(e.least_character_confidence, 0.4);
  EXPECT_EQ(e.repair_cost, 1.5);
  EXPECT_EQ(e.readings_taken, 3);
  EXPECT_EQ(e.readings_agreeing, 2);
  EXPECT_EQ(e.text_height, 12.0);
  EXPECT_TRUE(e.catalog_matched);
  EXPECT_EQ(e.catalog_cost, 0.5);
}

}  // namespace
}  // namespace librarian::vision
