#include "librarian/app/video_writer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "librarian/common/atomic_file.h"
#include "librarian/common/error.h"
#include "support/input_error.h"
#include "support/paths.h"
#include "support/run_command.h"

namespace librarian::app {
namespace {

using ::testing::HasSubstr;

const cv::Size kSize(160, 120);

/// A frame that differs from its neighbours: a square moving across a grey field.
cv::Mat frame_at(int i) {
  cv::Mat frame(kSize, CV_8UC3, cv::Scalar(90, 90, 90));
  cv::rectangle(frame, cv::Rect(10 + 4 * i, 40, 30, 30), cv::Scalar(40, 200, 240), cv::FILLED);
  return frame;
}

struct ReadBack {
  int frames = 0;
  cv::Size size;
};

ReadBack read_back(const std::filesystem::path& path) {
  cv::VideoCapture capture(path.string(), cv::CAP_FFMPEG);
  EXPECT_TRUE(capture.isOpened()) << path;
  ReadBack result;
  cv::Mat frame;
  while (capture.read(frame)) {
    ++result.frames;
    result.size = frame.size();
  }
  return result;
}

using testing::input_error_of;

TEST(VideoFileTest, WritesAnMp4ThatReadsBackFrameForFrame) {
  testing::TempDir dir("video_mp4");
  const auto path = dir.path() / "episode" / "out.mp4";
  VideoFile video(path, 24.0, kSize);
  EXPECT_EQ(video.partial_path(), dir.path() / "episode" / ".out.mp4.partial.mp4");
  for (int i = 0; i < 20; ++i) video.add(frame_at(i));
  cv::Mat grey(kSize, CV_8UC1, cv::Scalar(128));
  video.add(grey);  // grey frames are converted
  EXPECT_EQ(video.frames(), 21);
  EXPECT_FALSE(std::filesystem::exists(path));  // not before finish
  video.finish();
  ASSERT_TRUE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(video.partial_path()));
  const ReadBack back = read_back(path);
  EXPECT_EQ(back.frames, 21);
  EXPECT_EQ(back.size, kSize);
  // Debian's ffmpeg encodes H.264 (libx264), and ffprobe, a player's own reader, agrees
  EXPECT_EQ(video.codec(), "h264");
  const auto probe = testing::run_program(
      "/usr/bin/ffprobe", "-v error -select_streams v:0 -show_entries stream=codec_name -of csv=p=0 " + path.string());
  EXPECT_EQ(probe.exit_code, 0) << probe.stderr_text;
  EXPECT_EQ(probe.stdout_text, "h264\n");
}

TEST(VideoFileTest, WritesAnAvi) {
  testing::TempDir dir("video_avi");
  const auto path = dir.path() / "out.AVI";
  {
    VideoFile video(path, 10.0, kSize);
    for (int i = 0; i < 7; ++i) video.add(frame_at(i));
    video.finish();
  }
  ASSERT_TRUE(std::filesystem::exists(path));
  const ReadBack back = read_back(path);
  EXPECT_EQ(back.frames, 7);
  EXPECT_EQ(back.size, kSize);
}

TEST(VideoFileTest, AnUnfinishedVideoLeavesNoFile) {
  testing::TempDir dir("video_unfinished");
  const auto path = dir.path() / "out.mp4";
  std::filesystem::path partial;
  {
    VideoFile video(path, 24.0, kSize);
    partial = video.partial_path();
    for (int i = 0; i < 5; ++i) video.add(frame_at(i));
    EXPECT_TRUE(std::filesystem::exists(partial));
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(partial));
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST(VideoFileTest, AFailedRunLeavesTheOldVideoUntouched) {
  testing::TempDir dir("video_old");
  const auto path = dir.path() / "out.mp4";
  write_file_atomically(path, "the old video");
  {
    VideoFile video(path, 24.0, kSize);
    video.add(frame_at(0));
    EXPECT_THROW(video.add(cv::Mat(cv::Size(80, 60), CV_8UC3, cv::Scalar::all(0))), InputError);
    EXPECT_EQ(testing::read_file(path), "the old video");
  }  // the run gave up: destroyed unfinished
  EXPECT_EQ(testing::read_file(path), "the old video");

  VideoFile empty(path, 24.0, kSize);
  EXPECT_THROW(empty.finish(), RuntimeError);  // no frames: nothing replaces the old file
  EXPECT_EQ(testing::read_file(path), "the old video");

  VideoFile replacing(path, 24.0, kSize);
  replacing.add(frame_at(0));
  replacing.finish();
  EXPECT_EQ(read_back(path).frames, 1);
  EXPECT_THROW(replacing.add(frame_at(1)), RuntimeError);
}

TEST(VideoFileTest, WrongFramesThrow) {
  testing::TempDir dir("video_frames");
  VideoFile video(dir.path() / "out.mp4", 24.0, kSize);
  EXPECT_THAT(input_error_of([&] { video.add(cv::Mat(cv::Size(120, 160), CV_8UC3, cv::Scalar::all(0))); }),
              HasSubstr("frame 0 is 120x160, the video is 160x120"));
  EXPECT_THAT(input_error_of([&] { video.add(cv::Mat(kSize, CV_32FC3, cv::Scalar::all(0))); }), HasSubstr("8-bit"));
  EXPECT_THAT(input_error_of([&] { video.add(cv::Mat(kSize, CV_8UC4, cv::Scalar::all(0))); }), HasSubstr("4 channels"));
  EXPECT_THROW(video.add(cv::Mat()), InputError);
  EXPECT_EQ(video.frames(), 0);
}

TEST(VideoFileTest, BadSettingsThrowNamingTheFile) {
  testing::TempDir dir("video_settings");
  EXPECT_THAT(input_error_of([&] { VideoFile(dir.path() / "out.mkv", 24.0, kSize); }), HasSubstr("out.mkv"));
  EXPECT_THAT(input_error_of([&] { VideoFile(dir.path() / "out", 24.0, kSize); }), HasSubstr(".mp4 or .avi"));
  EXPECT_THAT(input_error_of([&] { VideoFile(dir.path() / "out.mp4", 0.0, kSize); }), HasSubstr("fps"));
  EXPECT_THAT(input_error_of([&] { VideoFile(dir.path() / "out.mp4", -5.0, kSize); }), HasSubstr("fps"));
  EXPECT_THAT(input_error_of([&] { VideoFile(dir.path() / "out.mp4", 24.0, cv::Size(0, 10)); }), HasSubstr("empty"));
  // a folder that cannot hold the file: its "parent" is a plain file
  const auto file = dir.path() / "plain";
  write_file_atomically(file, "x");
  EXPECT_THAT(input_error_of([&] { VideoFile(file / "out.mp4", 24.0, kSize); }), HasSubstr("plain"));
  // the temporary name is taken by a folder
  std::filesystem::create_directories(dir.path() / ".taken.mp4.partial.mp4");
  EXPECT_THAT(input_error_of([&] { VideoFile(dir.path() / "taken.mp4", 24.0, kSize); }), HasSubstr("cannot write"));
  std::filesystem::remove(dir.path() / ".taken.mp4.partial.mp4");
  std::filesystem::remove(file);
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

}  // namespace
}  // namespace librarian::app
