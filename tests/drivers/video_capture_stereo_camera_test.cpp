#include "librarian/drivers/video_capture_stereo_camera.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/videoio.hpp>

#include "librarian/common/error.h"
#include "librarian/hal/calibration_io.h"

namespace librarian::drivers {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

constexpr int kWidth = 64;
constexpr int kHeight = 48;
constexpr int kFrames = 5;

// a robot clock the test sets
class SetClock final : public hal::Clock {
 public:
  hal::Time now() const override { return time; }
  hal::ReturnStatus wait_until(hal::Time t) override {
    time = std::max(time, t);
    return hal::ReturnStatus::ok;
  }
  hal::Time time{0.0};
};

// a recording whose frame k is grey level `base` + 20 k all over (MJPG keeps that to a level or two)
void write_video(const fs::path& path, int base) {
  cv::VideoWriter writer(path.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25.0,
                         cv::Size(kWidth, kHeight), true);
  ASSERT_TRUE(writer.isOpened()) << path;
  for (int k = 0; k < kFrames; ++k) writer.write(cv::Mat(kHeight, kWidth, CV_8UC3, cv::Scalar::all(base + 20 * k)));
}

void write_calibration(const fs::path& path, int width, int height) {
  hal::StereoCalibration c;
  for (hal::CameraIntrinsics* side : {&c.left, &c.right}) {
    side->width = width;
    side->height = height;
    side->K << 50.0, 0.0, width / 2.0, 0.0, 50.0, height / 2.0, 0.0, 0.0, 1.0;
  }
  c.end_effector_frame = "tcp";
  c.ee_T_right.translation().x() = 0.09;
  std::ofstream(path) << hal::calibration_to_json(c).dump(2);
}

class VideoCaptureStereoCameraTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("librarian_stereo_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    write_video(dir_ / "left.avi", 10);
    write_video(dir_ / "right.avi", 110);
    write_calibration(dir_ / "calibration.json", kWidth, kHeight);
    config_.left_source = (dir_ / "left.avi").string();
    config_.right_source = (dir_ / "right.avi").string();
    config_.calibration_file = dir_ / "calibration.json";
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dir_;
  VideoCaptureStereoConfig config_;
  std::shared_ptr<SetClock> clock_ = std::make_shared<SetClock>();
};

double grey(const cv::Mat& image) { return cv::mean(image)[0]; }

TEST_F(VideoCaptureStereoCameraTest, EachGrabLatchesTheSameFrameOfBothCamerasStampedByTheClock) {
  VideoCaptureStereoCamera camera("stereo", config_, clock_);
  camera.configure();
  camera.activate();
  EXPECT_EQ(camera.calibration().left.width, kWidth);
  EXPECT_EQ(camera.calibration(hal::Readout::full).left.width, 2 * kWidth);
  for (int k = 0; k < kFrames; ++k) {
    clock_->time = hal::Time(0.04 * k);
    ASSERT_EQ(camera.grab(), hal::ReturnStatus::ok) << k;
    cv::Mat left, right;
    ASSERT_EQ(camera.retrieve(hal::CameraSide::left, left), hal::ReturnStatus::ok);
    ASSERT_EQ(camera.retrieve(hal::CameraSide::right, right), hal::ReturnStatus::ok);
    EXPECT_EQ(left.type(), CV_8UC3);
    EXPECT_EQ(left.size(), cv::Size(kWidth, kHeight));
    EXPECT_NEAR(grey(left), 10 + 20 * k, 4.0) << k;
    EXPECT_NEAR(grey(right), 110 + 20 * k, 4.0) << k;
    EXPECT_DOUBLE_EQ(camera.grab_stamp().count(), 0.04 * k);
  }
  // the recording's end: the grab fails and nothing stale is handed out
  EXPECT_EQ(camera.grab(), hal::ReturnStatus::error);
  cv::Mat image;
  EXPECT_EQ(camera.retrieve(hal::CameraSide::left, image), hal::ReturnStatus::error);
}

TEST_F(VideoCaptureStereoCameraTest, NothingIsGrabbedBeforeActivationAndAFileHasNoFullReadout) {
  VideoCaptureStereoCamera camera("stereo", config_, clock_);
  EXPECT_EQ(camera.set_readout(hal::Readout::full), hal::ReturnStatus::error);  // not configured
  camera.configure();
  EXPECT_EQ(camera.grab(), hal::ReturnStatus::error);  // not active
  cv::Mat image;
  EXPECT_EQ(camera.retrieve(hal::CameraSide::right, image), hal::ReturnStatus::error);
  EXPECT_EQ(camera.set_readout(hal::Readout::full), hal::ReturnStatus::error);
  EXPECT_EQ(camera.readout(), hal::Readout::decimated);
  EXPECT_EQ(camera.set_readout(hal::Readout::decimated), hal::ReturnStatus::ok);
}

TEST_F(VideoCaptureStereoCameraTest, ASourceThatDoesNotOpenOrDoesNotFitTheCalibrationIsNamed) {
  VideoCaptureStereoConfig missing = config_;
  missing.right_source = (dir_ / "no_such.avi").string();
  VideoCaptureStereoCamera a("stereo", missing, clock_);
  EXPECT_THAT([&] { a.configure(); },
              ::testing::ThrowsMessage<hal::SetupError>(HasSubstr("right camera's source '" + missing.right_source)));
  EXPECT_EQ(a.state(), hal::LifecycleState::unconfigured);
  write_calibration(dir_ / "wide.json", 640, 240);
  VideoCaptureStereoConfig wide = config_;
  wide.calibration_file = dir_ / "wide.json";
  VideoCaptureStereoCamera b("stereo", wide, clock_);
  EXPECT_THAT([&] { b.configure(); },
              ::testing::ThrowsMessage<hal::SetupError>(HasSubstr("gives 64x48 frames, the calibration")));
  VideoCaptureStereoConfig no_file = config_;
  no_file.calibration_file = dir_ / "absent.json";
  VideoCaptureStereoCamera c("stereo", no_file, clock_);
  EXPECT_THAT([&] { c.configure(); }, ::testing::ThrowsMessage<InputError>(HasSubstr("absent.json")));
}

TEST_F(VideoCaptureStereoCameraTest, AConfigOutOfRangeIsNamed) {
  VideoCaptureStereoConfig c = config_;
  c.calibration_file.clear();
  EXPECT_THAT([&] { VideoCaptureStereoCamera("stereo", c, clock_); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("calibration_file")));
  c = config_;
  c.full_readout_factor = 0;
  EXPECT_THAT([&] { VideoCaptureStereoCamera("stereo", c, clock_); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("full_readout_factor")));
  EXPECT_THAT([&] { VideoCaptureStereoCamera("stereo", config_, nullptr); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("clock")));
}

}  // namespace
}  // namespace librarian::drivers
