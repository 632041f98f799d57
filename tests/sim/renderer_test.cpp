#include "librarian/sim/renderer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "librarian/common/error.h"

namespace librarian::sim {
namespace {

// a camera at the origin looking along +x (MuJoCo cameras look along -z, y up), a red ball
// above the optical axis and a blue one to the right of it
constexpr const char* kTwoBalls = R"(
<mujoco>
  <visual><global offwidth="200" offheight="100"/><headlight ambient="0.6 0.6 0.6" diffuse="0.4 0.4 0.4"/></visual>
  <worldbody>
    <camera name="eye" pos="0 0 0" xyaxes="0 -1 0 0 0 1" fovy="60"/>
    <geom name="red" type="sphere" size="0.1" pos="2 0 0.4" rgba="1 0 0 1"/>
    <geom name="blue" type="sphere" size="0.1" pos="2 -0.9 0" rgba="0 0 1 1"/>
  </worldbody>
</mujoco>)";

cv::Point2d centroid_where(const cv::Mat& bgr, int channel) {
  double u = 0, v = 0, n = 0;
  for (int row = 0; row < bgr.rows; ++row) {
    for (int col = 0; col < bgr.cols; ++col) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(row, col);
      if (p[channel] > 120 && p[(channel + 1) % 3] < 60 && p[(channel + 2) % 3] < 60) {
        u += col;
        v += row;
        ++n;
      }
    }
  }
  EXPECT_GT(n, 20);
  return {u / n, v / n};
}

TEST(RendererTest, ImagesAreBgrWithRowZeroOnTop) {
  const auto model = Model::from_xml("balls.xml", kTwoBalls, {}, "balls");
  Data data(model);
  mj_forward(model->get(), data.get());
  Renderer renderer(model, GlBackend::osmesa, 200, 100);
  const cv::Mat image = renderer.render(data, model->id(mjOBJ_CAMERA, "eye"));
  ASSERT_EQ(image.type(), CV_8UC3);
  const cv::Point2d red = centroid_where(image, 2);   // channel 2 is red in BGR
  const cv::Point2d blue = centroid_where(image, 0);  // channel 0 is blue
  EXPECT_LT(red.y, 50.0 - 10.0);                      // above the middle row
  EXPECT_NEAR(red.x, 99.5, 2.0);
  EXPECT_GT(blue.x, 99.5 + 10.0);  // right of the middle column
  EXPECT_NEAR(blue.y, 49.5, 2.0);
}

TEST(RendererTest, AFreeViewSeesTheWorldFromWhereItIsPlaced) {
  const auto model = Model::from_xml("balls.xml", kTwoBalls, {}, "balls");
  Data data(model);
  mj_forward(model->get(), data.get());
  Renderer renderer(model, GlBackend::osmesa, 200, 100);
  // from the camera's side (-x), level: the red ball above the blue, both near the middle
  FreeView view;
  view.lookat = Eigen::Vector3d(2.0, -0.45, 0.2);
  view.distance = 2.5;
  view.azimuth = 0.0;
  view.elevation = 0.0;
  const cv::Mat image = renderer.render(data, view);
  ASSERT_EQ(image.size(), cv::Size(200, 100));
  const cv::Point2d red = centroid_where(image, 2);
  const cv::Point2d blue = centroid_where(image, 0);
  EXPECT_LT(red.y, blue.y);
  EXPECT_LT(red.x, blue.x);  // looking along +x, the world's -y is to the right
  view.distance = 0.0;
  EXPECT_THROW(renderer.render(data, view), InputError);
}

TEST(RendererTest, ImageLargerThanTheOffscreenBufferIsRejected) {
  const auto model = Model::from_xml("balls.xml", kTwoBalls, {}, "balls");
  EXPECT_THAT([&] { Renderer(model, GlBackend::osmesa, 640, 240); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("offwidth")));
}

TEST(RendererTest, UnknownCameraIsAnError) {
  const auto model = Model::from_xml("balls.xml", kTwoBalls, {}, "balls");
  Data data(model);
  Renderer renderer(model, GlBackend::osmesa, 200, 100);
  EXPECT_THROW(renderer.render(data, 5), InputError);
}

}  // namespace
}  // namespace librarian::sim
