#include "librarian/evaluation/fetch_film.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "librarian/common/error.h"
#include "support/paths.h"

namespace librarian::evaluation {
namespace {

std::shared_ptr<sim::SimSession> plain_shelf() {
  sim::SimBackendOptions options;
  options.scene = scene::load_scene_file(testing::source_dir() / "scenes/plain_shelf.yaml");
  return std::make_shared<sim::SimSession>(options);
}

TEST(FetchFilmTest, FilmsAFrameEachPeriodOfSimulatedTime) {
  const std::shared_ptr<sim::SimSession> session = plain_shelf();
  std::vector<cv::Mat> frames;
  {
    FetchFilm film(
        session, [&](const cv::Mat& frame) { frames.push_back(frame.clone()); }, 0.2);
    for (int i = 0; i < 500; ++i) session->world().advance(0.002);  // 1 s
    EXPECT_EQ(film.frames(), static_cast<int>(frames.size()));
    // the camera's last image takes the middle of the frame
    cv::Mat view(240, 640, CV_8UC3, cv::Scalar(0, 0, 200));
    film.on_view("aligned", view);
    session->world().advance(0.2);
  }
  session->world().advance(0.5);  // no longer filmed
  ASSERT_EQ(frames.size(), 7u);   // at 0, 0.2, ... 1.0 s, and 1.2 s with the view
  const cv::Mat& last = frames.back();
  EXPECT_EQ(last.type(), CV_8UC3);
  EXPECT_EQ(last.cols, 640);
  EXPECT_EQ(last.rows, 240 + 240 + 28);
  EXPECT_EQ(last.at<cv::Vec3b>(240 + 120, 320), cv::Vec3b(0, 0, 200));
  EXPECT_EQ(frames.front().at<cv::Vec3b>(240 + 120, 320), cv::Vec3b(0, 0, 0));  // none grabbed yet
  // the world outside is not black
  EXPECT_GT(cv::mean(last(cv::Rect(0, 0, 640, 240)))[0], 10.0);
}

TEST(FetchFilmTest, APeriodOutOfRangeIsAnInputError) {
  EXPECT_THROW(FetchFilm(
                   plain_shelf(), [](const cv::Mat&) {}, 0.0),
               InputError);
  EXPECT_THROW(FetchFilm(
                   plain_shelf(), [](const cv::Mat&) {}, 11.0),
               InputError);
}

}  // namespace
}  // namespace librarian::evaluation
