#include "librarian/evaluation/vision_evaluation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "librarian/common/error.h"

namespace librarian::evaluation {
namespace {

TEST(VisionEvaluationTest, CharacterErrorsAreTheEditDistanceWithoutSpaces) {
  EXPECT_EQ(character_errors("QA76.73 .C15 1995", "QA76.73 .C15 1995"), 0);
  EXPECT_EQ(character_errors("QA 76.73 .C15 1995", "QA76.73 .C15 1995"), 0);
  EXPECT_EQ(character_errors("QA76.73 .C16 1995", "QA76.73 .C15 1995"), 1);
  EXPECT_EQ(character_errors("QA76.73 1995", "QA76.73 .C15 1995"), 4);
  EXPECT_EQ(character_errors("", "QA76"), 4);
}

TEST(VisionEvaluationTest, OcrScoresCountLabelsByTheirWrongCharacters) {
  OcrScore score;
  for (int errors : {0, 0, 1, 2, 5}) score.add(errors);
  EXPECT_EQ(score.read, 5);
  EXPECT_EQ(score.read_fully, 2);
  EXPECT_EQ(score.one_or_two_wrong, 2);
  EXPECT_EQ(score.more_wrong, 1);
  const nlohmann::json j = score.to_json();
  EXPECT_DOUBLE_EQ(j["read_fully"].get<double>(), 0.4);
  EXPECT_DOUBLE_EQ(j["wrong_characters_per_label"].get<double>(), 8.0 / 5.0);
  EXPECT_EQ(OcrScore{}.to_json()["read_fully"].get<double>(), 0.0);
}

TEST(VisionEvaluationTest, AReliabilityTableBinsReadingsByTheirConfidence) {
  const std::vector<ReliabilityBin> bins =
      reliability_table({{0.05, false}, {0.95, true}, {0.99, false}, {1.0, true}, {0.85, true}, {0.1, true}});
  ASSERT_EQ(bins.size(), 10u);
  EXPECT_DOUBLE_EQ(bins[0].low, 0.0);
  EXPECT_EQ(bins[0].readings, 1);
  EXPECT_EQ(bins[0].right, 0);
  EXPECT_EQ(bins[1].readings, 1);  // 0.1 opens the second bin
  EXPECT_EQ(bins[8].readings, 1);
  EXPECT_EQ(bins[9].readings, 3);  // 1.0 closes the last
  EXPECT_EQ(bins[9].right, 2);
  EXPECT_DOUBLE_EQ(bins[9].high, 1.0);
  EXPECT_EQ(reliability_table({})[4].readings, 0);
}

TEST(VisionEvaluationTest, TheRefereeNeedsTheSimulatorAndGoodOptions) {
  const RobotMaker none = [](const RobotRequest&) { return hal::Robot{}; };
  VisionEvaluationOptions options;
  options.sweep_seconds = 0.0;
  EXPECT_THAT([&] { evaluate_vision(none, options); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("needs the simulator")));
  options.working_distance = 3.0;
  EXPECT_THAT([&] { evaluate_vision(none, options); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("--distance")));
  options.working_distance = 0.3;
  options.first_seed = 4;
  options.last_seed = 2;
  EXPECT_THAT([&] { evaluate_vision(none, options); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("--seeds")));
  const VisionEvaluation empty;
  EXPECT_EQ(empty.precision(), 0.0);
  EXPECT_THAT(format_table(empty, "tesseract"), ::testing::HasSubstr("segmentation precision"));
}

TEST(VisionEvaluationTest, AScoredReadingReadsBackAsWritten) {
  ScoredReading r;
  r.seed = 7;
  r.mode = "with_catalog";
  r.truth = "QA76.73 .C15 1995";
  r.text = "QA76.73 .C15 1995";
  r.right = true;
  r.confidence = 0.6;
  r.probability = 0.97;
  r.evidence.engine_confidence = 0.8;
  r.evidence.least_character_confidence = 0.5;
  r.evidence.repair_cost = 1.0;
  r.evidence.readings_taken = 3;
  r.evidence.readings_agreeing = 2;
  r.evidence.text_height = 11.5;
  r.evidence.catalog_matched = true;
  r.evidence.catalog_cost = 0.5;
  const ScoredReading back = ScoredReading::from_json(nlohmann::json::parse(r.to_json().dump()));
  EXPECT_EQ(back.to_json(), r.to_json());
  EXPECT_THROW(ScoredReading::from_json(nlohmann::json{{"mode", "as_read"}}), nlohmann::json::exception);
}

TEST(VisionEvaluationTest, ConfidentReadingsCountFromTheThresholdUp) {
  const ConfidentReadings c = confident_readings({{0.79, true}, {0.8, true}, {0.95, false}, {1.0, true}});
  EXPECT_EQ(c.readings, 3);
  EXPECT_EQ(c.right, 2);
  EXPECT_EQ(confident_readings({{0.5, true}}, 0.4).readings, 1);
}

}  // namespace
}  // namespace librarian::evaluation
