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

}  // namespace
}  // namespace librarian::evaluation
