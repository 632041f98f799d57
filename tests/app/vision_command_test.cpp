#include "librarian/app/vision_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "support/exact_camera.h"
#include "support/paths.h"
#include "support/run_command.h"

namespace librarian::app {
namespace {

using ::testing::HasSubstr;
using testing::run_librarian;

// the whole evaluation on the default scene, two seeds and a short sweep, held to the
// issue's targets where this small run can show them
TEST(VisionCommandTest, EndToEndOnTheDefaultSceneMeetsTheTargets) {
  testing::TempDir dir("eval_vision_plot");
  const auto result = run_librarian("eval-vision --seeds 1..2 --sweep-seconds 8 --fps 12 --json --plot " +
                                    dir.path().string() + " --readings " + (dir.path() / "readings.jsonl").string());
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  const nlohmann::json e = nlohmann::json::parse(result.stdout_text);
  // every scored reading in the readings file, in both modes, with its probability; the
  // model fits on them and the built-in one is checked on them
  std::ifstream readings(dir.path() / "readings.jsonl");
  int as_read = 0;
  for (std::string line; std::getline(readings, line);) {
    const nlohmann::json r = nlohmann::json::parse(line);
    as_read += r["mode"] == "as_read";
    EXPECT_GE(r["probability"].get<double>(), 0.0);
    EXPECT_LE(r["probability"].get<double>(), 1.0);
  }
  EXPECT_EQ(as_read, e["ocr"]["as_read"]["labels"].get<int>());
  for (const char* flags : {"", " --check", " --mode with_catalog"}) {
    const auto fit = run_librarian("calibrate-confidence " + (dir.path() / "readings.jsonl").string() + flags);
    EXPECT_EQ(fit.exit_code, 0) << flags << ": " << fit.stderr_text;
    EXPECT_THAT(fit.stdout_text, HasSubstr("weights: {")) << flags;
  }
  // the reliability of the confidence: every scored reading in one bin, and its plot
  int binned = 0;
  for (const nlohmann::json& bin : e["ocr"]["reliability"]["as_read"]["bins"]) binned += bin["readings"].get<int>();
  EXPECT_EQ(binned, e["ocr"]["as_read"]["labels"].get<int>()) << e.dump(2);
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "reliability.png"));
  EXPECT_GE(e["segmentation"]["precision"].get<double>(), 0.99) << e.dump(2);
  EXPECT_GE(e["segmentation"]["recall"].get<double>(), 0.99) << e.dump(2);
  EXPECT_GE(e["ocr"]["as_read"]["read_fully"].get<double>(), 0.95) << e.dump(2);
  EXPECT_LE(e["ocr"]["as_read"]["wrong_characters_per_label"].get<double>(), 0.1) << e.dump(2);
  EXPECT_GT(e["ocr"]["closer_looks"].get<int>(), 0) << e.dump(2);
  EXPECT_EQ(e["ocr"]["closer_looks_missed"].get<int>(), 0) << e.dump(2);
  EXPECT_GE(e["ocr"]["with_catalog"]["read_fully"].get<double>(), 0.95) << e.dump(2);
  EXPECT_LE(e["ocr"]["with_catalog"]["wrong_characters_per_label"].get<double>(), 0.1) << e.dump(2);
  EXPECT_GE(e["ocr"]["with_catalog_and_shelf_order"]["read_fully"].get<double>(),
            e["ocr"]["with_catalog"]["read_fully"].get<double>())
      << e.dump(2);
  EXPECT_GT(e["ocr"]["ms_per_label_as_read"].get<double>(), 0.0) << e.dump(2);
  EXPECT_LE(e["plane"]["normal_error_deg_max"].get<double>(), 1.0) << e.dump(2);
  EXPECT_LE(e["plane"]["aligned_tilt_deg_max"].get<double>(), 2.0) << e.dump(2);
  EXPECT_GE(e["tracking"]["tracked_fraction"].get<double>(), 0.99) << e.dump(2);
  EXPECT_GT(e["tracking"]["books"].get<int>(), 10);
  EXPECT_TRUE(e["notes"].empty()) << e.dump(2);
}

// dim light, seed 3: the label of a 1 cm book, its characters 2-3 px high in the reading view,
// reads as nothing; its neighbours read as the catalog's entries on either side of its own,
// so the shelf order says which book it is. Each label alone, the catalog cannot.
TEST(VisionCommandTest, TheShelfOrderIdentifiesALabelTooSmallToRead) {
  const std::string scene = (testing::source_dir() / "scenes/vision/dim_light.yaml").string();
  // from the aligned view alone: a closer look may read it, and this is the order's test
  const auto result =
      run_librarian("eval-vision --scene " + scene + " --seeds 3..3 --sweep-seconds 0 --no-closer-looks --json");
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  const nlohmann::json ocr = nlohmann::json::parse(result.stdout_text)["ocr"];
  const int labels = ocr["with_catalog"]["labels"].get<int>();
  ASSERT_GT(labels, 5) << ocr.dump(2);
  EXPECT_LT(ocr["with_catalog"]["read_fully"].get<double>(), 1.0) << ocr.dump(2);
  EXPECT_EQ(ocr["with_catalog_and_shelf_order"]["labels"].get<int>(), labels) << ocr.dump(2);
  EXPECT_EQ(ocr["with_catalog_and_shelf_order"]["read_fully"].get<double>(), 1.0) << ocr.dump(2);
  EXPECT_EQ(ocr["with_catalog_and_shelf_order"]["wrong_characters_per_label"].get<double>(), 0.0) << ocr.dump(2);
}

// the same label read from the stills of closer looks: at 0.18-0.20 m its characters are
// 10-12 px high in the full read-out, 5-6 px in the video frame, where it stays misread.
// With the camera exact: its noise and blur make the still read 2618 for 2018 (docs/vision.md,
// Known limits)
TEST(VisionCommandTest, StillsOfCloserLooksReadALabelTheVideoFramesDoNot) {
  testing::TempDir dir("exact_dim_light");
  const std::string scene = testing::exact_camera_scene(dir, "scenes/vision/dim_light.yaml").string();
  const auto stills = run_librarian("eval-vision --scene " + scene + " --seeds 3..3 --sweep-seconds 0 --json");
  ASSERT_EQ(stills.exit_code, 0) << stills.stderr_text;
  const nlohmann::json ocr = nlohmann::json::parse(stills.stdout_text)["ocr"];
  EXPECT_GT(ocr["closer_looks"].get<int>(), 0) << ocr.dump(2);
  EXPECT_EQ(ocr["as_read"]["read_fully"].get<double>(), 1.0) << ocr.dump(2);
  EXPECT_EQ(ocr["with_catalog"]["read_fully"].get<double>(), 1.0) << ocr.dump(2);
  const auto frames =
      run_librarian("eval-vision --scene " + scene + " --seeds 3..3 --sweep-seconds 0 --readout decimated --json");
  ASSERT_EQ(frames.exit_code, 0) << frames.stderr_text;
  const nlohmann::json video = nlohmann::json::parse(frames.stdout_text)["ocr"];
  EXPECT_LT(video["as_read"]["read_fully"].get<double>(), 1.0) << video.dump(2);
}

TEST(VisionCommandTest, BadOptionsAreInputErrors) {
  EXPECT_EQ(run_librarian("eval-vision --seeds 5..2").exit_code, 2);
  EXPECT_EQ(run_librarian("eval-vision --seeds x").exit_code, 2);
  EXPECT_EQ(run_librarian("eval-vision --seeds 1..-1").exit_code, 2);
  EXPECT_EQ(run_librarian("eval-vision --seeds 1..5x").exit_code, 2);
  EXPECT_EQ(run_librarian("eval-vision --misalignment -3").exit_code, 2);
  EXPECT_EQ(run_librarian("eval-vision --engine ocrad").exit_code, 2);
  EXPECT_EQ(run_librarian("eval-vision --readout half").exit_code, 2);
  const auto missing = run_librarian("eval-vision --scene /nonexistent/scene.yaml");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.stderr_text, HasSubstr("/nonexistent/scene.yaml"));
}

TEST(VisionCommandTest, CalibrateConfidenceNamesTheLineItCannotRead) {
  testing::TempDir dir("calibrate_confidence");
  const std::filesystem::path file = dir.path() / "readings.jsonl";
  {
    std::ofstream out(file);
    out << R"({"seed": 1, "mode": "as_read", "truth": "QA76 .C15", "text": "QA76 .C15", "confidence": 0.9,)"
        << R"( "probability": 0.9, "right": true, "engine_confidence": 0.9, "least_character_confidence": 0.8,)"
        << R"( "repair_cost": 0, "readings_taken": 1, "readings_agreeing": 1, "text_height": 12,)"
        << R"( "catalog_matched": false, "catalog_cost": 0})"
        << "\n"
        << R"({"mode": "as_read", "right": true})"
        << "\n";
  }
  const auto bad = run_librarian("calibrate-confidence " + file.string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.stderr_text, HasSubstr(file.string() + ":2"));
  const auto none = run_librarian("calibrate-confidence --mode with_catalog " + file.string());
  EXPECT_EQ(none.exit_code, 2);
}

}  // namespace
}  // namespace librarian::app
