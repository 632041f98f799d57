#include "librarian/sim/gl_context.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>

#include "librarian/common/embedded_resources.h"
#include "librarian/common/error.h"
#include "librarian/sim/renderer.h"
#include "support/warning_guard.h"

namespace librarian::sim {
namespace {

TEST(GlContextTest, ParsesBackendNamesAndRejectsOthers) {
  EXPECT_EQ(parse_gl_backend("osmesa"), GlBackend::osmesa);
  EXPECT_EQ(parse_gl_backend("egl"), GlBackend::egl);
  EXPECT_THAT(
      [] { parse_gl_backend("glfw"); },
      ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("unknown GL backend 'glfw' (choose osmesa or egl)")));
}

TEST(GlContextTest, EnvironmentChoosesTheDefault) {
  ::unsetenv("LIBRARIAN_GL");
  EXPECT_EQ(default_gl_backend(), GlBackend::osmesa);
  ::setenv("LIBRARIAN_GL", "egl", 1);
  EXPECT_EQ(default_gl_backend(), GlBackend::egl);
  ::setenv("LIBRARIAN_GL", "vulkan", 1);
  EXPECT_THAT([] { default_gl_backend(); }, ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("LIBRARIAN_GL")));
  ::unsetenv("LIBRARIAN_GL");
}

// each ctest case runs in its own process, so the two backends never meet in one
TEST(GlContextTest, OsmesaRendersTheRobotModel) {
  const auto model = Model::from_xml("robot.xml", std::string(resources::robot_mjcf()), {}, "robot");
  Renderer renderer(model, GlBackend::osmesa, 320, 120);
  EXPECT_EQ(renderer.gl().backend(), GlBackend::osmesa);
  EXPECT_THAT(renderer.gl().renderer(), ::testing::Not(::testing::IsEmpty()));
  Data data(model);
  mj_forward(model->get(), data.get());
  const cv::Mat image = renderer.render(data, model->id(mjOBJ_CAMERA, "camera_left"));
  EXPECT_EQ(image.cols, 320);
  EXPECT_EQ(image.rows, 120);
  EXPECT_EQ(image.type(), CV_8UC3);
}

// MuJoCo keeps the GL function pointers it loaded: a second context after the first is gone
// must still render (the GL library stays mapped)
TEST(GlContextTest, RenderersCanBeMadeOneAfterAnother) {
  const auto model = Model::from_xml("robot.xml", std::string(resources::robot_mjcf()), {}, "robot");
  Data data(model);
  mj_forward(model->get(), data.get());
  for (int round = 0; round < 3; ++round) {
    Renderer renderer(model, GlBackend::osmesa, 160, 60);
    EXPECT_EQ(renderer.render(data, 0).cols, 160);
  }
}

// EGL either renders (a GPU, or Mesa's surfaceless llvmpipe) or says why; it never falls back
// to OSMesa behind the caller's back
TEST(GlContextTest, EglRendersOrFailsClearly) {
  // landing on llvmpipe is logged as a warning, expected on a machine without a GPU
  const librarian::testing::AllowWarnings llvmpipe_is_fine;
  const auto model = Model::from_xml("robot.xml", std::string(resources::robot_mjcf()), {}, "robot");
  std::unique_ptr<Renderer> renderer;
  try {
    renderer = std::make_unique<Renderer>(model, GlBackend::egl, 320, 120);
  } catch (const RuntimeError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("EGL"));
    GTEST_SKIP() << "no EGL here: " << e.what();
  }
  EXPECT_EQ(renderer->gl().backend(), GlBackend::egl);
  // contexts share the device's display: one going away must not break another
  { Renderer second(model, GlBackend::egl, 64, 32); }
  Data data(model);
  mj_forward(model->get(), data.get());
  const cv::Mat image = renderer->render(data, model->id(mjOBJ_CAMERA, "camera_left"));
  EXPECT_EQ(image.cols, 320);
  EXPECT_EQ(image.rows, 120);
}

}  // namespace
}  // namespace librarian::sim
