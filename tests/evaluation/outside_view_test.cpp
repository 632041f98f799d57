#include "librarian/evaluation/outside_view.h"

#include <gtest/gtest.h>

#include "support/paths.h"

namespace librarian::evaluation {
namespace {

// what the inner observer was given
struct Seen final : tasks::GraspTaskObserver {
  cv::Size first;
  int reached = 0, cycles = 0, frames = 0;
  cv::Size frame;
  void on_approach_reached() override { ++reached; }
  void on_grasp_start(const cv::Mat& view) override { first = view.size(); }
  void on_cycle(const controllers::GraspSample&, const cv::Mat* f) override {
    ++cycles;
    if (f) {
      ++frames;
      frame = f->size();
    }
  }
};

TEST(OutsideViewFramesTest, EveryFrameGoesOnWithTheOutsideViewBeneathAndTheRestAsItIs) {
  sim::SimBackendOptions options;
  options.scene = testing::plain_scene();
  auto session = std::make_shared<sim::SimSession>(std::move(options));
  const hal::StereoCalibration& c = session->camera_calibration();
  Seen seen;
  OutsideViewFrames frames(session, &seen);
  const cv::Mat camera(c.left.height, c.left.width, CV_8UC3, cv::Scalar(10, 20, 30));
  frames.on_approach_reached();
  frames.on_grasp_start(camera);
  frames.on_cycle(controllers::GraspSample{}, nullptr);
  frames.on_cycle(controllers::GraspSample{}, &camera);
  EXPECT_EQ(seen.reached, 1);
  EXPECT_EQ(seen.first, cv::Size(c.left.width, 2 * c.left.height));
  EXPECT_EQ(seen.cycles, 2);
  EXPECT_EQ(seen.frames, 1);
  EXPECT_EQ(seen.frame, seen.first);
}

}  // namespace
}  // namespace librarian::evaluation
