#include "librarian/app/grasp_recording.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <opencv2/videoio.hpp>

#include <cmath>
#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "librarian/common/error.h"
#include "support/paths.h"

namespace librarian::app {
namespace {

TEST(GraspRecordingTest, PlotsAndVideoOfAGraspThatRan) {
  testing::TempDir dir("grasp_recording");
  GraspRecorder recorder(dir.path() / "plots", dir.path() / "grasp.avi", 24.0);
  recorder.set_target("QA76 .A1");
  const cv::Mat frame(240, 640, CV_8UC3, cv::Scalar(60, 120, 180));
  recorder.on_grasp_start(frame);
  for (int i = 0; i < 50; ++i) {
    controllers::GraspSample s;
    s.time = 0.002 * i;
    s.phase = i < 25 ? controllers::GraspPhase::reach : controllers::GraspPhase::left_nail;
    s.force = Eigen::Vector3d(0.1, 0.0, -0.5);
    s.gripper_width = 0.01;
    if (i % 10 == 0) s.lateral_error = 0.002 * std::exp(-0.1 * i);
    if (i == 0) {
      // the first frame's labels as segmented, the target's among them
      vision::LabelQuad label;
      label.corners = {cv::Point2f(300, 100), cv::Point2f(340, 100), cv::Point2f(340, 160), cv::Point2f(300, 160)};
      s.labels = {label};
      s.target_label = label;
      s.image_size = frame.size();
    }
    recorder.on_cycle(s, i % 10 == 0 ? &frame : nullptr);
  }
  recorder.finish(controllers::GraspParameters{});
  for (const char* png : {"force.png", "feature_error.png", "motion.png"}) {
    EXPECT_FALSE(cv::imread((dir.path() / "plots" / png).string()).empty()) << png;
  }
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "grasp.avi"));
  // each frame, with the force strip beneath it
  cv::VideoCapture video((dir.path() / "grasp.avi").string());
  ASSERT_TRUE(video.isOpened());
  cv::Mat first;
  ASSERT_TRUE(video.read(first));
  EXPECT_EQ(first.cols, 640);
  EXPECT_EQ(first.rows, 240 + 80);
  EXPECT_NEAR(cv::mean(first(cv::Rect(0, 0, 640, 200)))[2], 180.0, 8.0);  // the camera's frame on top
  EXPECT_GT(cv::mean(first(cv::Rect(0, 250, 640, 60)))[0], 200.0);        // the strip's light ground
  // the target's outline in green on the first frame, and its name above it; none on the next
  const auto green = [](const cv::Mat& image) {
    cv::Mat mask;
    cv::inRange(image, cv::Scalar(0, 170, 0), cv::Scalar(120, 255, 120), mask);
    return cv::countNonZero(mask);
  };
  EXPECT_GT(green(first(cv::Rect(290, 70, 70, 100))), 100);
  EXPECT_EQ(green(first(cv::Rect(0, 0, 250, 240))), 0);
  cv::Mat second;
  ASSERT_TRUE(video.read(second));
  EXPECT_EQ(green(second), 0);
}

TEST(GraspRecordingTest, TheVideoOpensOnTheReadingViewWithItsReadings) {
  testing::TempDir dir("grasp_recording_reading");
  GraspRecorder recorder(std::nullopt, dir.path() / "grasp.avi", 10.0);
  recorder.set_target("QA76 .A2");
  // a reading view at twice the grasp frames' size, as a full read-out's
  const cv::Mat view(480, 1280, CV_8UC3, cv::Scalar(60, 60, 60));
  vision::LabelQuad first, second;
  first.corners = {cv::Point2f(200, 100), cv::Point2f(280, 100), cv::Point2f(280, 220), cv::Point2f(200, 220)};
  second.corners = {cv::Point2f(800, 100), cv::Point2f(880, 100), cv::Point2f(880, 220), cv::Point2f(800, 220)};
  recorder.on_target_identified(view, {first, second}, {"QA76 .A1", "QA76 .A2"}, 1);
  const cv::Mat frame(240, 640, CV_8UC3, cv::Scalar(60, 120, 180));
  recorder.on_grasp_start(frame);
  recorder.on_cycle(controllers::GraspSample{}, &frame);
  recorder.finish(controllers::GraspParameters{});
  cv::VideoCapture video((dir.path() / "grasp.avi").string());
  ASSERT_TRUE(video.isOpened());
  EXPECT_EQ(video.get(cv::CAP_PROP_FRAME_COUNT), 2 * 10 + 1);  // two seconds of the reading view, then the grasp
  cv::Mat opening;
  ASSERT_TRUE(video.read(opening));
  ASSERT_EQ(opening.size(), cv::Size(640, 240 + 80));
  const auto coloured = [&](const cv::Rect& area, const cv::Scalar& low, const cv::Scalar& high) {
    cv::Mat mask;
    cv::inRange(opening(area), low, high, mask);
    return cv::countNonZero(mask);
  };
  // scaled to half: the first label outlined in yellow, the target in green, each with its reading
  const cv::Scalar yellow_low(0, 140, 160), yellow_high(110, 255, 255), green_low(0, 140, 0), green_high(130, 255, 130);
  EXPECT_GT(coloured(cv::Rect(95, 45, 50, 90), yellow_low, yellow_high), 50);
  EXPECT_GT(coloured(cv::Rect(395, 45, 50, 90), green_low, green_high), 50);
  EXPECT_GT(coloured(cv::Rect(395, 112, 80, 30), green_low, green_high), 10);  // its reading
  EXPECT_EQ(coloured(cv::Rect(0, 0, 90, 240), green_low, green_high), 0);
}

TEST(GraspRecordingTest, NoPlotsForAGraspThatNeverStartedAndBadPathsAreInputErrors) {
  testing::TempDir dir("grasp_recording_none");
  GraspRecorder recorder(dir.path() / "plots", std::nullopt, 24.0);
  recorder.finish(controllers::GraspParameters{});
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "plots"));
  EXPECT_THROW(GraspRecorder(std::nullopt, dir.path() / "grasp.gif", 24.0), InputError);
  std::ofstream(dir.path() / "file") << "x";
  EXPECT_THROW(GraspRecorder(dir.path() / "file", std::nullopt, 24.0), InputError);
  // a folder that could never be made is found before the grasp, not after it
  EXPECT_THAT([&] { GraspRecorder(dir.path() / "file" / "plots", std::nullopt, 24.0); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("is not a folder this process may write in")));
  EXPECT_THROW(GraspRecorder(std::nullopt, dir.path() / "file" / "grasp.mp4", 24.0), InputError);
  EXPECT_NO_THROW(GraspRecorder(dir.path() / "new" / "plots", dir.path() / "new" / "grasp.mp4", 24.0));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "new"));
}

}  // namespace
}  // namespace librarian::app
