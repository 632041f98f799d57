#include "librarian/app/grasp_evaluation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "librarian/common/error.h"
#include "support/paths.h"
#include "support/run_command.h"

namespace librarian::app {
namespace {

using ::testing::HasSubstr;
using testing::run_librarian;
using testing::TempDir;

// a 1.8 cm book of the default scene, seed 1, in front of the robot's view
constexpr const char* kBook = "QA791.84 .P641 X3 2013";

// the shelf order around narrow seed 4's PQ585 .P83 2013 v.1, as the catalog sorts it
const std::vector<std::string> kShelfOrder = {"PQ585 .H568 2021", "PQ585 .H971 1954", "PQ585 .P83 2013 v.1",
                                              "PQ585 .P83 2013 v.2", "PQ585 .P83 2013 v.3"};

TEST(IdentifyTargetTest, AnUnreadLabelBetweenTheTargetsNeighboursIsTheTarget) {
  const std::vector<SeenLabel> seen = {
      {"PQ585 .H568 2021", "PQ585 .H568 2021"}, {"PQ585 .H971 1954", "PQ585 .H971 1954"}, {std::nullopt, "PQ .L 3 w1"},
      {"PQ585 .P83 2013 v.2", "PQ585 .P83 2013 v.2"}};
  EXPECT_EQ(identify_target(seen, "PQ585 .P83 2013 v.1", kShelfOrder), 2u);
}

TEST(IdentifyTargetTest, ANeighbourMisreadTooStillPlacesTheTarget) {
  // the left neighbour read "PQ5 .M971 1934" (4 edits from PQ585 .H971 1954), the right exactly
  const std::vector<SeenLabel> seen = {
      {"PQ585 .H568 2021", "PQ585 .H568 2021"}, {std::nullopt, "PQ5 .M971 1934"}, {std::nullopt, "PQ .L 3 w1"},
      {"PQ585 .P83 2013 v.2", "PQ585 .P83 2013 v.2"}};
  EXPECT_EQ(identify_target(seen, "PQ585 .P83 2013 v.1", kShelfOrder), 2u);
  // with neither neighbour read exactly, nothing says which unread label it is
  std::vector<SeenLabel> both_misread = seen;
  both_misread[3] = {std::nullopt, "Q5 .R 2 v"};
  EXPECT_FALSE(identify_target(both_misread, "PQ585 .P83 2013 v.1", kShelfOrder).has_value());
}

TEST(IdentifyTargetTest, ARunOfUnreadLabelsAsLongAsTheCatalogsGapPlacesTheTargetInIt) {
  // narrow seed 4: H971 read confidently as "Q83 .H0 I98", the target as "PQ .Z I5 w1"; between
  // H568 and P83 v.2, read exactly, the catalog has two books and the view two unread labels
  const std::vector<SeenLabel> seen = {{"PQ585 .H568 2021", "PQ585 .H568 2021"}, {std::nullopt, "Q83 .H0 I98"},
                                       {std::nullopt, "PQ .Z I5 w1"}, {"PQ585 .P83 2013 v.2", "PQ585 .P83 2013 v.2"}};
  EXPECT_EQ(identify_target(seen, "PQ585 .P83 2013 v.1", kShelfOrder), 2u);
  // the target first in the run, and a run whose right end is no catalog entry: no answer
  const std::vector<std::string> longer = {"PQ585 .H568 2021", "PQ585 .P83 2013 v.1", "PQ585 .P83 2013 v.2",
                                           "PQ585 .P83 2013 v.3", "PQ585 .P9 2020"};
  const std::vector<SeenLabel> first = {{"PQ585 .H568 2021", "PQ585 .H568 2021"}, {std::nullopt, "PQ .Z I5 w1"},
                                        {std::nullopt, "ZZ 9"}, {std::nullopt, "ZZ 8"},
                                        {"PQ585 .P9 2020", "PQ585 .P9 2020"}};
  EXPECT_EQ(identify_target(first, "PQ585 .P83 2013 v.1", longer), 1u);
  std::vector<SeenLabel> unknown_end = first;
  unknown_end[4] = {"QA1 .A1 2000", "QA1 .A1 2000"};
  EXPECT_FALSE(identify_target(unknown_end, "PQ585 .P83 2013 v.1", longer).has_value());
  // one unread label more than the catalog's books between (a book out of place): no answer
  // from the order, and the readings are far from the call number
  std::vector<SeenLabel> one_more = seen;
  one_more.insert(one_more.begin() + 2, {std::nullopt, "ZZ"});
  EXPECT_FALSE(identify_target(one_more, "PQ585 .P83 2013 v.1", kShelfOrder).has_value());
}

// the whole grasp as a user runs it: reach, nails, regrasp, extraction, in simulation
TEST(GraspCommandTest, GraspsAndExtractsABookOfTheDefaultScene) {
  TempDir dir("grasp_default");
  const std::string plots = (dir.path() / "plots").string();
  const auto result = run_librarian(std::string("grasp --seed 1 --book \"") + kBook + "\" --plot " + plots);
  ASSERT_EQ(result.exit_code, 0) << result.stdout_text << result.stderr_text;
  const nlohmann::json j = nlohmann::json::parse(result.stdout_text);
  EXPECT_TRUE(j["success"].get<bool>()) << j.dump(2);
  EXPECT_EQ(j["reason"], "book held");
  for (const char* key : {"time_s", "s_per_cm", "book_width_cm", "peak_force_n", "slip_mm", "neighbour_displacement_mm"}) {
    EXPECT_TRUE(j.contains(key) && j[key].is_number()) << key;
  }
  EXPECT_LT(std::abs(j["lateral_error_at_contact_mm"].get<double>()), 2.0);
  EXPECT_LT(j["neighbour_displacement_mm"].get<double>(), 10.0);
  EXPECT_LT(j["peak_force_n"].get<double>(), 40.0);
  // the sensor's estimate of the held book
  EXPECT_NEAR(j["payload_kg"].get<double>(), j["book_mass_kg"].get<double>(), 0.05);
  // the servo's error decays exponentially with about 1/lambda
  ASSERT_TRUE(j["servo_time_constant_s"].is_number());
  EXPECT_NEAR(j["servo_time_constant_s"].get<double>(), 0.25, 0.1);
  for (const char* png : {"force.png", "feature_error.png", "motion.png"}) {
    const cv::Mat image = cv::imread((dir.path() / "plots" / png).string());
    EXPECT_FALSE(image.empty()) << png;
  }
}

// a book leaning on its neighbour: the roll servo turns the nails to its lean before contact.
// One leaning each way; seed 2's nail met the spine 2.36 mm off while the blind approach
// still carried the servo's last speeds as a drift (before 4f1a3f8)
TEST(GraspCommandTest, ALeaningBookIsGraspedWithTheNailsRolledToItsLean) {
  const std::string scene = (testing::source_dir() / "scenes/grasp/tilted_books.yaml").string();
  const std::pair<const char*, const char*> cases[] = {{"1", "QC512.97 .B234 1989 v.3"}, {"2", "PQ548 .C764 1981 v.2"}};
  for (const auto& [seed, book] : cases) {
    const auto result = run_librarian("grasp --scene " + scene + " --seed " + seed + " --book \"" + book + "\"");
    ASSERT_EQ(result.exit_code, 0) << result.stdout_text << result.stderr_text;
    const nlohmann::json j = nlohmann::json::parse(result.stdout_text);
    EXPECT_TRUE(j["success"].get<bool>()) << j.dump(2);
    ASSERT_TRUE(j["book_lean_deg"].is_number()) << j.dump(2);
    EXPECT_GT(std::abs(j["book_lean_deg"].get<double>()), 5.0) << book;
    EXPECT_LT(std::abs(j["roll_error_at_contact_deg"].get<double>()), 1.5) << book;
    EXPECT_LT(std::abs(j["lateral_error_at_contact_mm"].get<double>()), 2.0) << book;
    EXPECT_LT(j["neighbour_displacement_mm"].get<double>(), 10.0) << book;
    EXPECT_TRUE(j["unsettled_books"].empty()) << j["unsettled_books"].dump();
  }
}

// the catalog records these as beyond the gripper's limits: nothing moves, the reason is given
TEST(GraspCommandTest, RefusesBeforeTheAttemptBooksBeyondTheGrippersLimits) {
  const std::string scene = (testing::source_dir() / "scenes/grasp/beyond_limits.yaml").string();
  const std::pair<const char*, const char*> cases[] = {{"L2133.99 .M7 2007", "100 mm wide"},
                                                       {"QA2169.2 .X4 v.3", "weighs 3.93 kg"}};
  for (const auto& [book, why] : cases) {
    const auto result = run_librarian("grasp --scene " + scene + " --seed 1 --book \"" + book + "\"");
    ASSERT_EQ(result.exit_code, 0) << result.stdout_text << result.stderr_text;
    const nlohmann::json j = nlohmann::json::parse(result.stdout_text);
    EXPECT_TRUE(j["refused"].get<bool>()) << j.dump(2);
    EXPECT_FALSE(j["success"].get<bool>());
    EXPECT_THAT(j["reason"].get<std::string>(), HasSubstr("refused before the attempt"));
    EXPECT_THAT(j["reason"].get<std::string>(), HasSubstr(why));
    EXPECT_EQ(j["time_s"].get<double>(), 0.0);
  }
}

// heavy_slippery seed 3: this label touches its neighbour's with no dark line between them.
// Once no view of the approach segmented it alone near where it must be, and the grasp
// stopped before contact (before that, it servoed on a quad that took in the neighbour's
// label and put the nail 21 mm off, on the neighbour). The segmentation now cuts the two
// where their papers' grey steps, and the book is held
TEST(GraspCommandTest, ALabelTouchingItsNeighboursWithNoLineBetweenIsCutOutAndItsBookHeld) {
  const std::string scene = (testing::source_dir() / "scenes/grasp/heavy_slippery.yaml").string();
  const auto result = run_librarian("grasp --scene " + scene + " --seed 3 --book \"PN236 .D7 1951\"");
  ASSERT_EQ(result.exit_code, 0) << result.stdout_text << result.stderr_text;
  const nlohmann::json j = nlohmann::json::parse(result.stdout_text);
  EXPECT_TRUE(j["success"].get<bool>()) << j.dump(2);
  ASSERT_TRUE(j["lateral_error_at_contact_mm"].is_number()) << j.dump(2);
  EXPECT_LT(std::abs(j["lateral_error_at_contact_mm"].get<double>()), 2.0);
  EXPECT_LT(j["neighbour_displacement_mm"].get<double>(), 1.0);
}

TEST(GraspCommandTest, BadBooksAreClearErrors) {
  auto result = run_librarian("grasp --book \"QA 76\"");
  EXPECT_EQ(result.exit_code, 2);
  result = run_librarian("grasp --book \"ZZ9999 .A1 2000\"");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.stderr_text, HasSubstr("not on any shelf"));
  result = run_librarian("grasp --book \"QA76.73 .C15 1995\" --setup-error 0.5");
  EXPECT_EQ(result.exit_code, 2);
  result = run_librarian("grasp");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.stderr_text, HasSubstr("--book"));
}

TEST(GraspCommandTest, TheBuiltInFeatureTargetIsWhatTheCalibrationLearns) {
  const FeatureCalibration learned = calibrate_grasp_feature(std::nullopt, 1, "");
  const FeatureCalibration built_in = default_feature_calibration();
  EXPECT_NEAR(learned.x, built_in.x, 1e-6);
  EXPECT_NEAR(learned.depth, built_in.depth, 1e-6);
  EXPECT_DOUBLE_EQ(learned.width, built_in.width);
}

TEST(GraspCommandTest, ACalibrationFileIsReadAndCheckedFieldByField) {
  TempDir dir("grasp_calibration");
  const auto out = dir.path() / "feature.json";
  ASSERT_EQ(run_librarian("calibrate-grasp --out " + out.string()).exit_code, 0);
  const FeatureCalibration c = load_feature_calibration(out);
  EXPECT_NEAR(c.x, default_feature_calibration().x, 1e-6);
  const auto bad = dir.path() / "bad.json";
  std::ofstream(bad) << R"({"x": 0.1, "depth": -1, "width": 0.01})";
  try {
    load_feature_calibration(bad);
    FAIL() << "a negative depth was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("'depth'"));
    EXPECT_THAT(e.what(), HasSubstr("bad.json"));
  }
  std::ofstream(bad) << "{ not json";
  EXPECT_THROW(load_feature_calibration(bad), InputError);
}

TEST(GraspCommandTest, BenchmarkBooksHaveFreeNeighbours) {
  const std::vector<std::string> books = benchmark_books(std::nullopt, 1, 3);
  ASSERT_EQ(books.size(), 3u);
  EXPECT_EQ(books.front(), kBook);
}

}  // namespace
}  // namespace librarian::app
