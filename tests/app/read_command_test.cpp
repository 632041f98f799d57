#include "librarian/app/read_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "support/paths.h"
#include "support/run_command.h"
#include "vision/synthetic_labels.h"

namespace librarian::app {
namespace {

using ::testing::HasSubstr;
using testing::run_librarian;
using testing::TempDir;
using vision::testing::PlacedLabel;

const std::vector<PlacedLabel> kLabels = {{"QA76.73 .C15 1995", {140, 120}},
                                          {"PQ548 .C764 1981 v.2", {330, 120}, {84, 116}},
                                          {"QA76.9 .D3 1988", {500, 120}}};

// the three labels on a shelf, written to DIR/shelf.png (empty when the write fails)
std::string write_shelf(const TempDir& dir) {
  scene::LabelPrinter printer;
  const std::string image = (dir.path() / "shelf.png").string();
  return cv::imwrite(image, vision::testing::shelf_with_labels(printer, kLabels)) ? image : std::string();
}

TEST(ReadCommandTest, ReadsTheLabelsOfAnImageAsJson) {
  TempDir dir("read_single");
  const std::string image = write_shelf(dir);
  ASSERT_FALSE(image.empty());
  const auto result = run_librarian("read " + image + " --json");
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  const nlohmann::json out = nlohmann::json::parse(result.stdout_text);
  ASSERT_EQ(out.at("labels").size(), kLabels.size());
  for (std::size_t i = 0; i < kLabels.size(); ++i) {
    const nlohmann::json& label = out["labels"][i];
    EXPECT_EQ(label.at("id").get<int>(), static_cast<int>(i) + 1);
    EXPECT_EQ(label.at("text").get<std::string>(), kLabels[i].call_number);
    EXPECT_GT(label.at("confidence").get<double>(), 0.5);
    // A top-left, B top-right, C bottom-right, D bottom-left, in pixels
    const auto truth = vision::testing::true_quad(kLabels[i]);
    ASSERT_EQ(label.at("corners").size(), 4u);
    for (std::size_t k = 0; k < 4; ++k) {
      EXPECT_NEAR(label["corners"][k][0].get<double>(), truth.corners[k].x, 2.5);
      EXPECT_NEAR(label["corners"][k][1].get<double>(), truth.corners[k].y, 2.5);
    }
  }
  EXPECT_TRUE(out.at("plane").is_null());
  // the same without --json is a table
  const auto table = run_librarian("read " + image);
  ASSERT_EQ(table.exit_code, 0);
  EXPECT_THAT(table.stdout_text, HasSubstr("QA76.9 .D3 1988"));
}

TEST(ReadCommandTest, LabelsFoundInAFrameAreReadInItsStill) {
  // the shelf as a full read-out, and the frame it decimates to (each 2x2 block averaged):
  // in the frame the labels' text is 4-5 px high
  TempDir dir("read_still");
  scene::LabelPrinter printer;
  const cv::Mat still = vision::testing::shelf_with_labels(printer, kLabels);
  cv::Mat frame;
  cv::resize(still, frame, cv::Size(still.cols / 2, still.rows / 2), 0.0, 0.0, cv::INTER_AREA);
  const std::string still_file = (dir.path() / "still.png").string(), frame_file = (dir.path() / "frame.png").string();
  ASSERT_TRUE(cv::imwrite(still_file, still));
  ASSERT_TRUE(cv::imwrite(frame_file, frame));
  const auto result = run_librarian("read " + frame_file + " --still " + still_file + " --json");
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  const nlohmann::json out = nlohmann::json::parse(result.stdout_text);
  EXPECT_EQ(out.at("still").get<std::string>(), still_file);
  ASSERT_EQ(out.at("labels").size(), kLabels.size());
  for (std::size_t i = 0; i < kLabels.size(); ++i) {
    const nlohmann::json& label = out["labels"][i];
    EXPECT_EQ(label.at("text").get<std::string>(), kLabels[i].call_number);
    // the corners are the frame's: a still's pixel 2u + 0.5 is the frame's u
    const auto truth = vision::testing::true_quad(kLabels[i]);
    for (std::size_t k = 0; k < 4; ++k) {
      EXPECT_NEAR(label["corners"][k][0].get<double>(), (truth.corners[k].x - 0.5) / 2.0, 1.5);
      EXPECT_NEAR(label["corners"][k][1].get<double>(), (truth.corners[k].y - 0.5) / 2.0, 1.5);
    }
  }
  // the frame alone does not read them all
  const auto alone = run_librarian("read " + frame_file + " --json");
  ASSERT_EQ(alone.exit_code, 0) << alone.stderr_text;
  int right = 0;
  const nlohmann::json frame_only = nlohmann::json::parse(alone.stdout_text);
  for (std::size_t i = 0; i < frame_only.at("labels").size() && i < kLabels.size(); ++i) {
    right += frame_only["labels"][i].at("text").get<std::string>() == kLabels[i].call_number ? 1 : 0;
  }
  EXPECT_LT(right, static_cast<int>(kLabels.size()));
  // a still of another view's size is an error naming it
  cv::Mat odd;
  cv::resize(still, odd, cv::Size(still.cols, still.rows * 3 / 2));
  const std::string odd_file = (dir.path() / "odd_still.png").string();
  ASSERT_TRUE(cv::imwrite(odd_file, odd));
  const auto bad = run_librarian("read " + frame_file + " --still " + odd_file);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.stderr_text, HasSubstr("odd_still.png"));
  EXPECT_THAT(bad.stderr_text, HasSubstr("whole multiple"));
}

TEST(ReadCommandTest, APairWithItsCalibrationGivesThePlaneAndTheAlignment) {
  TempDir dir("read_pair");
  const std::string out = (dir.path() / "view").string();
  ASSERT_EQ(run_librarian("render --out " + out).exit_code, 0);
  const auto result = run_librarian("read " + out + "/left.png --right " + out + "/right.png --calibration " + out +
                                    "/calibration.json --json");
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  const nlohmann::json plane = nlohmann::json::parse(result.stdout_text).at("plane");
  ASSERT_TRUE(plane.at("valid").get<bool>()) << plane.dump();
  // the render's camera looks square at the books, 0.45 m from the labels
  EXPECT_LT(plane.at("tilt_deg").get<double>(), 2.0);
  EXPECT_NEAR(plane.at("distance_m").get<double>(), 0.45, 0.05);
  EXPECT_EQ(plane.at("alignment").at("ee_T_ee_aligned").size(), 4u);
}

TEST(ReadCommandTest, TracksLabelsOverASequence) {
  TempDir dir("read_sequence");
  scene::LabelPrinter printer;
  std::filesystem::create_directories(dir.path() / "frames");
  for (int frame = 0; frame < 8; ++frame) {
    const std::string name = (dir.path() / "frames" / ("frame" + std::to_string(frame) + ".png")).string();
    ASSERT_TRUE(cv::imwrite(name, vision::testing::shelf_with_labels(printer, kLabels, {-3.0F * frame, 0.0F})));
  }
  const auto result = run_librarian("read --sequence " + (dir.path() / "frames").string() + " --json");
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  const nlohmann::json out = nlohmann::json::parse(result.stdout_text);
  EXPECT_EQ(out.at("frames").get<int>(), 8);
  ASSERT_EQ(out.at("tracks").size(), kLabels.size());
  for (std::size_t i = 0; i < kLabels.size(); ++i) {
    EXPECT_EQ(out["tracks"][i].at("text").get<std::string>(), kLabels[i].call_number);
    EXPECT_EQ(out["tracks"][i].at("frames_seen").get<int>(), 8);
  }
}

TEST(ReadCommandTest, ACatalogFileGivesEachLabelItsEntry) {
  TempDir dir("read_catalog");
  const std::string image = write_shelf(dir);
  ASSERT_FALSE(image.empty());
  const std::string catalog = (dir.path() / "catalog.txt").string();
  std::ofstream(catalog)
      << "# the shelf's books, and others\n\nQA76.73 .C15 1995\n  PQ548 .C764 1981 v.2  # two lines' parts\n"
         "QA76.9 .D3 1988\nQA76.9 .D35 1988\nPR907 .O53 1997\n";
  const auto result = run_librarian("read " + image + " --catalog " + catalog + " --json");
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  const nlohmann::json out = nlohmann::json::parse(result.stdout_text);
  ASSERT_EQ(out.at("labels").size(), kLabels.size());
  for (std::size_t i = 0; i < kLabels.size(); ++i) {
    const nlohmann::json& label = out["labels"][i];
    ASSERT_TRUE(label.at("catalog_entry").is_string()) << label.dump();
    EXPECT_EQ(label["catalog_entry"].get<std::string>(), kLabels[i].call_number);
    EXPECT_EQ(label.at("text").get<std::string>(), kLabels[i].call_number);
    EXPECT_TRUE(label.at("as_read").is_string());
  }
  // without a catalog there is no entry
  const auto plain = run_librarian("read " + image + " --json");
  ASSERT_EQ(plain.exit_code, 0) << plain.stderr_text;
  EXPECT_TRUE(nlohmann::json::parse(plain.stdout_text)["labels"][0].at("catalog_entry").is_null());
}

TEST(ReadCommandTest, ABadCatalogFileNamesItsLine) {
  TempDir dir("read_bad_catalog");
  const std::string image = write_shelf(dir);
  ASSERT_FALSE(image.empty());
  const std::string catalog = (dir.path() / "catalog.txt").string();
  std::ofstream(catalog) << "QA76.73 .C15 1995\n# fine so far\nQA 76.9 D3 .1988x\n";
  auto result = run_librarian("read " + image + " --catalog " + catalog);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.stderr_text, HasSubstr("catalog.txt:3"));
  EXPECT_THAT(result.stderr_text, HasSubstr("not a call number"));
  std::ofstream(catalog) << "# nothing but comments\n";
  result = run_librarian("read " + image + " --catalog " + catalog);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.stderr_text, HasSubstr("no call numbers"));
  result =
      run_librarian("read --sequence " + dir.path().string() + " --catalog " + (dir.path() / "missing.txt").string());
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.stderr_text, HasSubstr("missing.txt"));
}

TEST(ReadCommandTest, BadInputIsAClearErrorWithExitTwo) {
  TempDir dir("read_bad");
  const std::string corrupt = (dir.path() / "corrupt.png").string();
  std::ofstream(corrupt) << "not a png at all";
  auto result = run_librarian("read " + corrupt);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.stderr_text, HasSubstr("corrupt.png"));
  result = run_librarian("read " + (dir.path() / "missing.png").string());
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.stderr_text, HasSubstr("missing.png"));
  result = run_librarian("read " + corrupt + " --right " + corrupt);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.stderr_text, HasSubstr("--calibration"));
  result = run_librarian("read");
  EXPECT_EQ(result.exit_code, 2);
  // a sequence names its corrupt frame; an empty folder is no sequence
  result = run_librarian("read --sequence " + dir.path().string());
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.stderr_text, HasSubstr("corrupt.png"));
  std::filesystem::create_directories(dir.path() / "empty");
  result = run_librarian("read --sequence " + (dir.path() / "empty").string());
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.stderr_text, HasSubstr("no images"));
  result = run_librarian("read " + corrupt + " --engine ocrad");
  EXPECT_EQ(result.exit_code, 2);
}

}  // namespace
}  // namespace librarian::app
