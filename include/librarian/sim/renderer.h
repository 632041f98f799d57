#pragma once
/// @file
/// Off-screen rendering of a model's cameras to images.

#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "librarian/sim/gl_context.h"
#include "librarian/sim/model.h"

namespace librarian::sim {

/// Renders named cameras of one model at a fixed image size. Owns its GL context, MuJoCo's
/// rendering context and its abstract scene; use it from the thread that made it.
class Renderer {
 public:
  /// @throws RuntimeError when the GL backend fails; InputError when the model's off-screen
  ///         buffer (<visual><global offwidth offheight>) is smaller than the image.
  Renderer(std::shared_ptr<const Model> model, GlBackend backend, int width, int height);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Renders camera `camera_id` of the model in state `data` as 8-bit BGR, row 0 on top.
  /// `data` is not changed (MuJoCo's API takes it non-const).
  cv::Mat render(Data& data, int camera_id);
  /// The same at `scale` times the image size in each direction, over the same field of view.
  /// @throws InputError when the model's off-screen buffer is smaller than that image, or a
  ///         scale below 1
  cv::Mat render(Data& data, int camera_id, int scale);

  int width() const { return width_; }
  int height() const { return height_; }
  const GlContext& gl() const { return *gl_; }

 private:
  std::shared_ptr<const Model> model_;
  std::unique_ptr<GlContext> gl_;
  int width_;
  int height_;
  mjvScene scene_;
  mjvOption option_;
  mjrContext context_;
  cv::Mat rgb_;  // reused read-back buffer, at the image size
};

}  // namespace librarian::sim
