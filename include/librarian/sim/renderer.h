#pragma once
/// @file
/// Off-screen rendering of a model's cameras to images.

#include <memory>
#include <string>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "librarian/sim/gl_context.h"
#include "librarian/sim/model.h"

namespace librarian::sim {

/// A camera placed freely, as MuJoCo's viewer places its own: looking at `lookat` (m, world)
/// from `distance` (m) away, turned `azimuth` (degrees, about the world's z from its x) and
/// `elevation` (degrees, negative: from above).
struct FreeView {
  Eigen::Vector3d lookat = Eigen::Vector3d::Zero();
  double distance = 3.0;
  double azimuth = 90.0;
  double elevation = -20.0;
};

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

  /// Renders the world from a free view (the model's default field of view) at the image
  /// size: an outside view of the robot. @throws InputError for a view that is not finite or
  /// a distance that is not positive.
  cv::Mat render(Data& data, const FreeView& view);

  int width() const { return width_; }
  /// Images rendered so far (each render() call is one, whatever its scale or view).
  long frames() const { return frames_; }
  int height() const { return height_; }
  const GlContext& gl() const { return *gl_; }

 private:
  cv::Mat render_camera(Data& data, mjvCamera& camera, int scale);

  std::shared_ptr<const Model> model_;
  std::unique_ptr<GlContext> gl_;
  int width_;
  int height_;
  mjvScene scene_;
  mjvOption option_;
  mjrContext context_;
  cv::Mat rgb_;  // reused read-back buffer, at the image size
  long frames_ = 0;
};

}  // namespace librarian::sim
