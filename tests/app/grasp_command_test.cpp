#include "librarian/app/grasp_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <opencv2/videoio.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "librarian/common/error.h"
#include "librarian/tasks/feature_calibration.h"
#include "support/exact_camera.h"
#include "support/paths.h"
#include "support/run_command.h"

namespace librarian::app {
namespace {

using ::testing::HasSubstr;
using testing::run_librarian;
using testing::TempDir;

// a 1.8 cm book of the default scene, seed 1, in front of the robot's view
constexpr const char* kBook = "QA791.84 .P641 X3 2013";

// the whole grasp as a user runs it: reach, nails, regrasp, extraction, in simulation
TEST(GraspCommandTest, GraspsAndExtractsABookOfTheDefaultScene) {
  TempDir dir("grasp_default");
  const std::string plots = (dir.path() / "plots").string();
  const auto result = run_librarian(std::string("grasp --seed 1 --book \"") + kBook + "\" --plot " + plots);
  ASSERT_EQ(result.exit_code, 0) << result.stdout_text << result.stderr_text;
  const nlohmann::json j = nlohmann::json::parse(result.stdout_text);
  EXPECT_TRUE(j["success"].get<bool>()) << j.dump(2);
  EXPECT_EQ(j["reason"], "book held");
  for (const char* key :
       {"time_s", "s_per_cm", "book_width_cm", "peak_force_n", "slip_mm", "neighbour_displacement_mm"}) {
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

// the video a viewer can follow: the left camera, the robot seen from outside beneath it, and
// the wrist's push and the phase in a strip at the bottom, at the camera's rate
TEST(GraspCommandTest, AVideoShowsTheCameraOverAnOutsideViewAndTheForce) {
  TempDir dir("grasp_video");
  const auto video = dir.path() / "grasp.mp4";
  const auto result = run_librarian(std::string("grasp --seed 1 --book \"") + kBook + "\" --video " + video.string());
  ASSERT_EQ(result.exit_code, 0) << result.stdout_text << result.stderr_text;
  const nlohmann::json j = nlohmann::json::parse(result.stdout_text);
  cv::VideoCapture capture(video.string());
  ASSERT_TRUE(capture.isOpened());
  cv::Mat frame;
  ASSERT_TRUE(capture.read(frame));
  EXPECT_EQ(frame.cols, 640);
  EXPECT_EQ(frame.rows, 240 + 240 + 80);
  cv::Scalar mean, deviation;
  cv::meanStdDev(frame(cv::Rect(0, 240, 640, 240)), mean, deviation);
  EXPECT_GT(deviation[0], 10.0);  // the outside view shows the robot and the shelves
  const double frames = capture.get(cv::CAP_PROP_FRAME_COUNT);
  EXPECT_GT(frames, 0.8 * 25.0 * j["grasp_time_s"].get<double>());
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
// the catalog records neither thickness nor mass: the spine is seen too wide before anything
// touches it
TEST(GraspCommandTest, RefusesABookSeenWiderThanTheJawsBeforeTouchingIt) {
  const std::string scene = (testing::source_dir() / "scenes/grasp/beyond_limits.yaml").string();
  const auto result = run_librarian("grasp --scene " + scene + " --seed 1 --book \"L2133.99 .M7 2007\"");
  ASSERT_EQ(result.exit_code, 0) << result.stdout_text << result.stderr_text;
  const nlohmann::json j = nlohmann::json::parse(result.stdout_text);
  EXPECT_TRUE(j["refused"].get<bool>()) << j.dump(2);
  EXPECT_FALSE(j["success"].get<bool>());
  EXPECT_EQ(j["failure"], "refused_too_wide");
  EXPECT_THAT(j["reason"].get<std::string>(), HasSubstr("refused before touching: the spine is seen 100 mm wide"));
  EXPECT_NEAR(j["seen_width_mm"].get<double>(), 10.0 * j["book_width_cm"].get<double>(), 2.0);
  EXPECT_EQ(j["time_s"].get<double>(), 0.0);
}

// nor its mass: a book within the jaws is grasped, weighed clear of the shelf and, heavier
// than the grip holds, refused (an answer, exit 0) after the put-back's motion. Where the book
// ends up is not checked: this one turned in the pads and is not put back cleanly yet
// (docs/grasp.md, Known limits)
TEST(GraspCommandTest, RefusesABookWeighedHeavierThanTheGripHolds) {
  const std::string scene = (testing::source_dir() / "scenes/grasp/beyond_limits.yaml").string();
  const auto result = run_librarian("grasp --scene " + scene + " --seed 2 --book \"PN9239 .L26\"");
  ASSERT_EQ(result.exit_code, 0) << result.stdout_text << result.stderr_text;
  const nlohmann::json j = nlohmann::json::parse(result.stdout_text);
  EXPECT_TRUE(j["refused"].get<bool>()) << j.dump(2);
  EXPECT_EQ(j["failure"], "refused_too_heavy");
  EXPECT_THAT(j["reason"].get<std::string>(), HasSubstr("on the wrist sensor"));
  EXPECT_THAT(j["reason"].get<std::string>(), HasSubstr("put back"));
  EXPECT_GT(j["book_mass_kg"].get<double>(), 3.21);
  bool put_back = false;
  for (const auto& e : j["events"]) put_back = put_back || e["phase"] == "put_back";
  EXPECT_TRUE(put_back);
}

// heavy_slippery seed 3: this label touches its neighbour's with no dark line between them.
// Once no view of the approach segmented it alone near where it must be, and the grasp
// stopped before contact (before that, it servoed on a quad that took in the neighbour's
// label and put the nail 21 mm off, on the neighbour). The segmentation now cuts the two
// where their papers' grey steps, and the book is held. With the camera exact: its noise and
// blur soften that step, and then the quad takes in the neighbour again (docs/grasp.md,
// Known limits)
TEST(GraspCommandTest, ALabelTouchingItsNeighboursWithNoLineBetweenIsCutOutAndItsBookHeld) {
  TempDir dir("exact_heavy_slippery");
  const std::string scene = testing::exact_camera_scene(dir, "scenes/grasp/heavy_slippery.yaml").string();
  const auto result = run_librarian("grasp --scene " + scene + " --seed 3 --book \"PN236 .D7 1951\"");
  ASSERT_EQ(result.exit_code, 0) << result.stdout_text << result.stderr_text;
  const nlohmann::json j = nlohmann::json::parse(result.stdout_text);
  EXPECT_TRUE(j["success"].get<bool>()) << j.dump(2);
  ASSERT_TRUE(j["lateral_error_at_contact_mm"].is_number()) << j.dump(2);
  EXPECT_LT(std::abs(j["lateral_error_at_contact_mm"].get<double>()), 2.0);
  EXPECT_LT(j["neighbour_displacement_mm"].get<double>(), 1.0);
}

// the default scene with the books of every shelf of the middle module free; seed 1's
// bottom-shelf book, whose reading view the arm cannot reach from its placement, and its
// top-shelf book, whose approach it cannot reach, are refusals with a reason: answers, exit 0
TEST(GraspCommandTest, ABookNoPlacementReachesIsARefusalNotAnError) {
  testing::TempDir dir("grasp_out_of_reach");
  const auto scene = dir.path() / "every_shelf.yaml";
  std::ifstream in(testing::source_dir() / "scenes/default.yaml");
  std::ostringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::string radius = "dynamic_radius: 0.5";
  ASSERT_NE(yaml.find(radius), std::string::npos);
  yaml.replace(yaml.find(radius), radius.size(), "dynamic_radius: 1.2");
  std::ofstream(scene) << yaml;
  // two books of the bottom shelf, under the lowest label height this arm reaches
  for (const char* book : {"QC2356.8 .X7 D5 1959", "L2133 .X6 1958"}) {
    const auto result = run_librarian("grasp --scene " + scene.string() + " --book \"" + book + "\"");
    ASSERT_EQ(result.exit_code, 0) << book << result.stderr_text;
    const nlohmann::json j = nlohmann::json::parse(result.stdout_text);
    EXPECT_FALSE(j["success"]) << book;
    EXPECT_TRUE(j["refused"]) << book;
    EXPECT_EQ(j["failure"], "refused_out_of_reach") << book;
    EXPECT_EQ(j["reason"].get<std::string>().rfind("out of reach: ", 0), 0u) << j["reason"];
  }
}

// a book pressed between its neighbours, 0.2 mm from each (the pressed-runs scene, seed 1):
// the wedge parts a seam on either side and the book is held, its neighbours left in place
TEST(GraspCommandTest, ABookPressedBetweenItsNeighboursIsHeld) {
  TempDir dir("grasp_pressed");
  const std::string scene = (testing::source_dir() / "scenes/grasp/pressed_runs.yaml").string();
  const std::string book = "QA2169 .X472 1954";
  const auto generated = run_librarian("scene --scene " + scene + " --seed 1 --out " + dir.path().string());
  ASSERT_EQ(generated.exit_code, 0) << generated.stderr_text;
  const nlohmann::json books = nlohmann::json::parse(std::ifstream(dir.path() / "manifest.json"))["books"];
  std::size_t i = 0;
  while (i < books.size() && books[i]["call_number"] != book) ++i;
  ASSERT_TRUE(i > 0 && i + 1 < books.size()) << book;
  // the gaps along the shelf (world y, the bookcase turned -90 degrees) to either neighbour
  for (const std::size_t n : {i - 1, i + 1}) {
    const double apart =
        std::abs(books[i]["pose"]["position"][1].get<double>() - books[n]["pose"]["position"][1].get<double>());
    const double gap = apart - 0.5 * (books[i]["size"][0].get<double>() + books[n]["size"][0].get<double>());
    EXPECT_LT(gap, 0.0003) << books[n]["call_number"];
  }
  const auto result = run_librarian("grasp --scene " + scene + " --seed 1 --book \"" + book + "\"");
  ASSERT_EQ(result.exit_code, 0) << result.stdout_text << result.stderr_text;
  const nlohmann::json j = nlohmann::json::parse(result.stdout_text);
  EXPECT_TRUE(j["success"].get<bool>()) << j.dump(2);
  EXPECT_LT(j["neighbour_displacement_mm"].get<double>(), 10.0);
}

// a small sample of the whole-bookcase benchmark's evaluation range (docs/benchmarks.md,
// Seed ranges), as CI runs it: every book drawn is scored, with a reason, and no grasp ends
// at a safety limit, moves a neighbour 1 cm, or touches a welded book. Which books are held
// is the benchmark's figure, not this test's
TEST(GraspCommandTest, AnEvaluationSampleOfTheWholeBookcaseRunsSafelyToTheEnd) {
  const std::string scene = (testing::source_dir() / "scenes/grasp/whole_bookcase.yaml").string();
  const auto result =
      run_librarian("eval-grasp --scene " + scene + " --seeds 2001..2001 --books 2 --draw shelves --json");
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  const nlohmann::json j = nlohmann::json::parse(result.stdout_text);
  ASSERT_EQ(j["grasps"].size(), 2u);
  for (const nlohmann::json& g : j["grasps"]) {
    EXPECT_NE(g.value("failure", std::string()), "error") << g.dump(2);
    EXPECT_FALSE(g.value("reason", std::string()).empty()) << g.dump(2);
    EXPECT_LT(g["neighbour_displacement_mm"].get<double>(), 10.0) << g.dump(2);
  }
  EXPECT_EQ(j["limit_violations"], 0);
  EXPECT_EQ(j["grasps_that_touched_a_welded_book"], 0);
  EXPECT_EQ(j["grasps_in_scenes_not_at_rest"], 0);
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
  // the simulator's referee reads the scene's own catalog: another one is not silently ignored
  result = run_librarian("grasp --book \"QA76.73 .C15 1995\" --catalog " +
                         (testing::source_dir() / "scenes/default.yaml").string());
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.stderr_text, HasSubstr("--catalog is for drivers other than sim"));
}

TEST(GraspCommandTest, ACalibrationFileIsReadAndCheckedFieldByField) {
  TempDir dir("grasp_calibration");
  const auto out = dir.path() / "feature.json";
  const auto scene = dir.path() / "default_exact_camera.yaml";
  std::ofstream(scene) << testing::with_exact_camera(scene::default_scene_yaml());
  ASSERT_EQ(run_librarian("calibrate-grasp --scene " + scene.string() + " --out " + out.string()).exit_code, 0);
  const tasks::FeatureCalibration c = tasks::load_feature_calibration(out);
  EXPECT_NEAR(c.x, tasks::default_feature_calibration().x, 1e-6);
  const auto bad = dir.path() / "bad.json";
  std::ofstream(bad) << R"({"x": 0.1, "depth": -1, "width": 0.01})";
  try {
    tasks::load_feature_calibration(bad);
    FAIL() << "a negative depth was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("'depth'"));
    EXPECT_THAT(e.what(), HasSubstr("bad.json"));
  }
  std::ofstream(bad) << "{ not json";
  EXPECT_THROW(tasks::load_feature_calibration(bad), InputError);
}

}  // namespace
}  // namespace librarian::app
