#include "librarian/sim/renderer.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "librarian/common/error.h"

namespace librarian::sim {
namespace {

// MuJoCo renders into its off-screen buffer, which must hold the image
void check_buffer(const mjModel* m, int width, int height) {
  if (m->vis.global.offwidth < width || m->vis.global.offheight < height) {
    throw InputError("model's off-screen buffer is " + std::to_string(m->vis.global.offwidth) + "x" +
                     std::to_string(m->vis.global.offheight) + ", smaller than the image " + std::to_string(width) +
                     "x" + std::to_string(height) + " (set <visual><global offwidth offheight>)");
  }
}

}  // namespace

Renderer::Renderer(std::shared_ptr<const Model> model, GlBackend backend, int width, int height)
    : model_(std::move(model)), gl_(make_gl_context(backend)), width_(width), height_(height) {
  const mjModel* m = model_->get();
  check_buffer(m, width, height);
  mjv_defaultScene(&scene_);
  mjv_defaultOption(&option_);
  mjr_defaultContext(&context_);
  // room for every geom of the model, and MuJoCo's own decorations
  mjv_makeScene(m, &scene_, std::max(4000, 2 * m->ngeom + 1000));
  mjr_makeContext(m, &context_, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  if (context_.currentBuffer != mjFB_OFFSCREEN) {
    mjr_freeContext(&context_);
    mjv_freeScene(&scene_);
    throw RuntimeError("MuJoCo could not switch to its off-screen buffer");
  }
  rgb_.create(height_, width_, CV_8UC3);
}

Renderer::~Renderer() {
  try {
    gl_->make_current();
    mjr_freeContext(&context_);
  } catch (const std::exception&) {
    // without a current context the GL objects go with the context itself
  }
  mjv_freeScene(&scene_);
}

cv::Mat Renderer::render(Data& data, int camera_id) { return render(data, camera_id, 1); }

cv::Mat Renderer::render(Data& data, int camera_id, int scale) {
  const mjModel* m = model_->get();
  if (camera_id < 0 || camera_id >= m->ncam) {
    throw InputError("renderer: camera id " + std::to_string(camera_id) + " is not in the model");
  }
  if (scale < 1) throw InputError("renderer: scale " + std::to_string(scale) + " is below 1");
  mjvCamera camera;
  mjv_defaultCamera(&camera);
  camera.type = mjCAMERA_FIXED;
  camera.fixedcamid = camera_id;
  return render_camera(data, camera, scale);
}

cv::Mat Renderer::render(Data& data, const FreeView& view) {
  if (!view.lookat.allFinite() || !(view.distance > 0.0) || !std::isfinite(view.azimuth) ||
      !std::isfinite(view.elevation)) {
    throw InputError("renderer: a free view needs a finite point to look at and a positive distance");
  }
  mjvCamera camera;
  mjv_defaultCamera(&camera);
  camera.type = mjCAMERA_FREE;
  for (int i = 0; i < 3; ++i) camera.lookat[i] = view.lookat[i];
  camera.distance = view.distance;
  camera.azimuth = view.azimuth;
  camera.elevation = view.elevation;
  return render_camera(data, camera, 1);
}

cv::Mat Renderer::render_camera(Data& data, mjvCamera& camera, int scale) {
  const mjModel* m = model_->get();
  const int width = width_ * scale, height = height_ * scale;
  check_buffer(m, width, height);
  gl_->make_current();
  ++frames_;
  // the camera's fovy spans the viewport's height, so a larger viewport sees the same field
  const mjrRect viewport{0, 0, width, height};
  cv::Mat scaled_rgb;
  cv::Mat& rgb = scale == 1 ? rgb_ : scaled_rgb;
  rgb.create(height, width, CV_8UC3);
  mjv_updateScene(m, data.get(), &option_, nullptr, &camera, mjCAT_ALL, &scene_);
  mjr_render(viewport, &scene_, &context_);
  mjr_readPixels(rgb.data, nullptr, viewport, &context_);
  // OpenGL's rows start at the bottom; images start at the top
  cv::Mat bgr;
  cv::flip(rgb, bgr, 0);
  cv::cvtColor(bgr, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

}  // namespace librarian::sim
