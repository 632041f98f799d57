#include "librarian/tasks/shelf_reading.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>

#include "librarian/common/error.h"
#include "librarian/kinematics/librarian_arm.h"
#include "librarian/tasks/grasp_task.h"
#include "support/fake_robot.h"

namespace librarian::tasks {
namespace {

using ::testing::HasSubstr;

class Recorder final : public ShelfReadingObserver {
 public:
  void on_view(const std::string& name, const cv::Mat&) override { views.push_back(name); }
  void on_arrival(const RobotReadings&, const vision::PlaneEstimate&) override { ++arrivals; }
  void on_aligned(const RobotReadings&) override { ++alignments; }
  void on_sweep_frame(int frame, const RobotReadings& readings, const std::vector<vision::TrackedLabel>&) override {
    frames.push_back(frame);
    last_x = readings.odometry.pose.x;
  }
  std::vector<std::string> views;
  int arrivals = 0, alignments = 0;
  std::vector<int> frames;
  double last_x = 0.0;
};

class ShelfReadingTest : public ::testing::Test {
 protected:
  ShelfReadingTest()
      : world_(std::make_shared<testing::FakeWorld>()),
        arm_(kinematics::librarian_arm_model()),
        session_(testing::make_fake_robot(world_, arm_, grasp_posture())) {
    start_robot(session_.robot());
  }
  std::shared_ptr<testing::FakeWorld> world_;
  kinematics::ArmModel arm_;
  RobotSession session_;
};

// a robot with no simulator behind it: a blank wall has no plane, and the step says so
TEST_F(ShelfReadingTest, NoPlaneInABlankViewIsANoteAndNoMotion) {
  ReadingStats stats;
  Recorder recorder;
  const Eigen::VectorXd before = session_.robot().arm->joint_state().position;
  EXPECT_FALSE(align_to_books(session_.robot(), arm_, ShelfReadingOptions{}, stats, recorder).has_value());
  ASSERT_EQ(stats.notes.size(), 1u);
  EXPECT_THAT(stats.notes[0], HasSubstr("no plane estimate"));
  EXPECT_EQ(recorder.views, std::vector<std::string>{"arrival"});
  EXPECT_EQ(recorder.arrivals, 0);
  EXPECT_EQ(session_.robot().arm->joint_state().position, before);
}

TEST_F(ShelfReadingTest, ABlankShelfViewHasNoLabelsToRead) {
  ReadingStats stats;
  Recorder recorder;
  const Catalog catalog({{"QA76 .A1", {}, {}, std::nullopt, std::nullopt}});
  const std::unique_ptr<vision::OcrEngine> engine = vision::make_ocr_engine("tesseract");
  const ShelfReading reading =
      read_shelf_view(session_.robot(), arm_, catalog, *engine, ShelfReadingOptions{}, stats, recorder);
  EXPECT_TRUE(reading.labels.empty());
  EXPECT_TRUE(reading.arm_back);
  EXPECT_EQ(stats.ocr_labels, 0);
  // the still of the full read-out is seen beside the video frame
  EXPECT_EQ(recorder.views, (std::vector<std::string>{"aligned", "aligned_still"}));
  EXPECT_EQ(world_->readout, hal::Readout::decimated);
}

// the base carries the camera along the shelf at the asked speed, a frame at each period
TEST_F(ShelfReadingTest, TheSweepMovesTheBaseAlongTheShelfAndSeesEveryFrame) {
  ReadingStats stats;
  Recorder recorder;
  const std::unique_ptr<vision::OcrEngine> engine = vision::make_ocr_engine("tesseract");
  vision::VisionPipeline pipeline(*engine);
  SweepOptions options;
  options.seconds = 1.0;
  options.speed = 0.02;
  options.frame_rate = 10.0;
  options.along = Eigen::Vector3d(1.0, 0.0, 0.3);  // the camera's x, pitched: only its floor part counts
  const SweepResult result = sweep_shelf(session_.robot(), pipeline, options, stats, recorder);
  EXPECT_EQ(result.frames, 10);
  EXPECT_EQ(recorder.frames.front(), 1);
  EXPECT_EQ(recorder.frames.back(), 10);
  EXPECT_TRUE(stats.notes.empty());
  EXPECT_NEAR(session_.robot().base->odometry().pose.x, 0.02, 1e-3);
  EXPECT_NEAR(session_.robot().base->odometry().pose.y, 0.0, 1e-12);
  // and the base was told to stop when the sweep ended
  EXPECT_EQ(session_.robot().base->odometry().twist.vx, 0.0);
  EXPECT_EQ(session_.robot().base->odometry().twist.vy, 0.0);
  options.frame_rate = 0.0;
  EXPECT_THROW(sweep_shelf(session_.robot(), pipeline, options, stats, recorder), InputError);
}

TEST_F(ShelfReadingTest, ASweepWhoseCameraFailsStopsWithANote) {
  world_->camera_fails = true;
  ReadingStats stats;
  Recorder recorder;
  const std::unique_ptr<vision::OcrEngine> engine = vision::make_ocr_engine("tesseract");
  vision::VisionPipeline pipeline(*engine);
  const SweepResult result = sweep_shelf(session_.robot(), pipeline, SweepOptions{}, stats, recorder);
  EXPECT_EQ(result.frames, 0);
  ASSERT_EQ(stats.notes.size(), 1u);
  EXPECT_THAT(stats.notes[0], HasSubstr("sweep stopped: the camera failed to grab"));
}

}  // namespace
}  // namespace librarian::tasks
