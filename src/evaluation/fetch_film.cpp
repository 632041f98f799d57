#include "librarian/evaluation/fetch_film.h"

#include <cmath>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "librarian/common/error.h"
#include "librarian/common/units.h"
#include "librarian/controllers/book_grasp.h"

namespace librarian::evaluation {
namespace {

constexpr int kCaptionHeight = 28;  // px

// behind the robot and above it, looking where it faces, a little from its right
sim::FreeView behind(const Eigen::Vector3d& base) {
  sim::FreeView view;
  const double yaw = base[2];
  view.lookat = Eigen::Vector3d(base[0] + 0.6 * std::cos(yaw), base[1] + 0.6 * std::sin(yaw), 0.8);
  view.distance = 3.2;
  view.azimuth = units::degrees(yaw) - 25.0;
  view.elevation = -28.0;
  return view;
}

}  // namespace

FetchFilm::FetchFilm(std::shared_ptr<sim::SimSession> session, FrameSink sink, double period,
                     tasks::ShelfReadingObserver* views)
    : session_(std::move(session)), sink_(std::move(sink)), period_(period), views_(views) {
  if (!(period >= 0.02 && period <= 10.0)) throw InputError("fetch film: the period must be in [0.02, 10] s");
  next_ = session_->world().time();
  session_->world().set_after_advance([this] { on_advance(); });
}

FetchFilm::~FetchFilm() { session_->world().set_after_advance({}); }

void FetchFilm::on_view(const std::string& name, const cv::Mat& left) {
  camera_ = left.clone();
  doing_ = "reading: " + name;
  if (views_) views_->on_view(name, left);
}

void FetchFilm::on_grasp_start(const cv::Mat& first_view) {
  camera_ = first_view.clone();
  doing_ = "grasp";
}

void FetchFilm::on_cycle(const controllers::GraspSample& sample, const cv::Mat* frame) {
  if (frame) camera_ = frame->clone();
  doing_ = fmt::format("grasp: {}", controllers::to_string(sample.phase));
}

void FetchFilm::on_advance() {
  const double now = session_->world().time();
  if (now + 1e-9 < next_) return;
  next_ += period_ * std::max(1.0, std::floor((now - next_) / period_) + 1.0);
  sink_(compose());
  ++frames_;
}

// the outside view over the camera's last image (black before the first) and a caption
cv::Mat FetchFilm::compose() {
  sim::RobotWorld& world = session_->world();
  cv::Mat outside = session_->renderer().render(world.data(), behind(world.base_pose()));
  cv::Mat camera = camera_.empty() ? cv::Mat(outside.size(), outside.type(), cv::Scalar::all(0)) : camera_;
  if (camera.channels() == 1) cv::cvtColor(camera, camera, cv::COLOR_GRAY2BGR);
  if (camera.size() != outside.size()) cv::resize(camera, camera, outside.size());
  cv::Mat caption(kCaptionHeight, outside.cols, outside.type(), cv::Scalar::all(24));
  cv::putText(caption, fmt::format("t {:6.1f} s   {}", world.time(), doing_), {8, 19}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
              cv::Scalar::all(235), 1, cv::LINE_AA);
  cv::Mat frame;
  cv::vconcat(std::vector<cv::Mat>{outside, camera, caption}, frame);
  return frame;
}

}  // namespace librarian::evaluation
