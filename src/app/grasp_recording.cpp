#include "librarian/app/grasp_recording.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <unistd.h>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <opencv2/imgproc.hpp>

#include "librarian/app/plot.h"
#include "librarian/common/error.h"

namespace librarian::app {
namespace {

// files can be written in `folder`: its nearest existing folder is one this process may write
// in (`what` names the option and its value in the error)
void check_can_write_in(const std::filesystem::path& folder, const std::string& what) {
  std::filesystem::path existing = std::filesystem::absolute(folder);
  std::error_code error;
  while (!std::filesystem::exists(existing, error) && existing != existing.root_path())
    existing = existing.parent_path();
  if (!std::filesystem::is_directory(existing, error) || ::access(existing.c_str(), W_OK) != 0) {
    throw InputError(what + ": " + existing.string() + " is not a folder this process may write in");
  }
}

}  // namespace

GraspRecorder::GraspRecorder(std::optional<std::filesystem::path> plot_dir, std::optional<std::filesystem::path> video,
                             double frame_rate)
    : plot_dir_(std::move(plot_dir)), video_path_(std::move(video)), frame_rate_(frame_rate) {
  if (plot_dir_ && std::filesystem::exists(*plot_dir_) && !std::filesystem::is_directory(*plot_dir_)) {
    throw InputError("--plot " + plot_dir_->string() + ": exists and is not a folder");
  }
  if (plot_dir_) check_can_write_in(*plot_dir_, "--plot " + plot_dir_->string());
  if (video_path_) {
    const std::string extension = video_path_->extension().string();
    if (extension != ".mp4" && extension != ".avi") {
      throw InputError("--video " + video_path_->string() + ": must end in .mp4 or .avi");
    }
    check_can_write_in(std::filesystem::absolute(*video_path_).parent_path(), "--video " + video_path_->string());
  }
}

void GraspRecorder::on_target_identified(const cv::Mat& view, const std::vector<vision::LabelQuad>& labels,
                                         const std::vector<std::string>& readings, std::size_t target) {
  if (!video_path_) return;
  reading_view_ = view.clone();
  // lines and text as thick as the view is larger than the frames it is shrunk to
  const double scale = 0.35 * std::max(1.0, view.cols / 640.0);
  const int line = std::max(1, cvRound(view.cols / 640.0));
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const bool is_target = i == target;
    std::vector<cv::Point> corners;
    for (const cv::Point2f& c : labels[i].corners) corners.emplace_back(cvRound(c.x), cvRound(c.y));
    cv::polylines(reading_view_, corners, true, is_target ? cv::Scalar(60, 220, 60) : cv::Scalar(0, 210, 255),
                  is_target ? 3 * line : line, cv::LINE_AA);
    if (i >= readings.size()) continue;
    // each reading under its label, a line for each of its parts as the label has them, the
    // target's in green
    const cv::Scalar colour = is_target ? cv::Scalar(60, 220, 60) : cv::Scalar(0, 210, 255);
    std::istringstream parts(readings[i]);
    int row = 1;
    for (std::string part; parts >> part; ++row) {
      const cv::Point at(cvRound(labels[i].corners[3].x), cvRound(labels[i].corners[3].y) + cvRound(row * 30 * scale));
      cv::putText(reading_view_, part, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 3 * line, cv::LINE_AA);
      cv::putText(reading_view_, part, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, line, cv::LINE_AA);
    }
  }
}

void GraspRecorder::on_grasp_start(const cv::Mat& first_view) {
  started_ = true;
  if (!video_path_) return;
  video_ =
      std::make_unique<VideoFile>(*video_path_, frame_rate_, cv::Size(first_view.cols, first_view.rows + kStripHeight));
  if (reading_view_.empty()) return;
  // the reading view, at the frames' size, for two seconds before the grasp
  cv::Mat view;
  cv::resize(reading_view_, view, first_view.size(), 0.0, 0.0, cv::INTER_AREA);
  cv::Mat strip(kStripHeight, view.cols, CV_8UC3, cv::Scalar(250, 250, 250));
  const std::string text =
      target_.empty() ? std::string("reading view: the target identified") : "reading view: " + target_ + " identified";
  cv::putText(strip, text, cv::Point(6, 16), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(30, 30, 30), 1, cv::LINE_AA);
  cv::Mat both;
  cv::vconcat(view, strip, both);
  for (int i = 0; i < static_cast<int>(std::lround(2.0 * frame_rate_)); ++i) video_->add(both);
  reading_view_.release();
}

cv::Mat GraspRecorder::with_strip(const cv::Mat& frame, const controllers::GraspSample& s) const {
  cv::Mat strip(kStripHeight, frame.cols, CV_8UC3, cv::Scalar(250, 250, 250));
  // the push on the wrist over the last kStripSeconds, 0-kStripNewtons up the strip
  const double t0 = std::max(0.0, s.time - kStripSeconds);
  const auto at = [&](double t, double f) {
    const double x = (t - t0) / kStripSeconds * (frame.cols - 1);
    const double y = (kStripHeight - 6) - std::clamp(f / kStripNewtons, 0.0, 1.0) * (kStripHeight - 26);
    return cv::Point(static_cast<int>(x), static_cast<int>(y));
  };
  cv::line(strip, at(t0, 0.0), at(t0 + kStripSeconds, 0.0), cv::Scalar(180, 180, 180), 1);
  for (std::size_t i = 1; i < t_.size(); ++i) {
    if (t_[i] < t0) continue;
    cv::line(strip, at(std::max(t_[i - 1], t0), push_[i - 1]), at(t_[i], push_[i]), cv::Scalar(200, 60, 20), 2,
             cv::LINE_AA);
  }
  const std::string text = fmt::format("t {:5.2f} s   {}   push {:5.1f} N   width {:4.1f} mm", s.time,
                                       controllers::to_string(s.phase), -s.force.z(), s.gripper_width * 1000.0);
  cv::putText(strip, text, cv::Point(6, 16), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(30, 30, 30), 1, cv::LINE_AA);
  cv::Mat both;
  cv::vconcat(frame, strip, both);
  return both;
}

void GraspRecorder::draw_labels(cv::Mat& frame, const controllers::GraspSample& s) {
  const auto outline = [&](const vision::LabelQuad& label, const cv::Scalar& colour, int thickness) {
    std::vector<cv::Point> corners;
    for (const cv::Point2f& c : label.corners) corners.emplace_back(cvRound(c.x), cvRound(c.y));
    cv::polylines(frame, corners, true, colour, thickness, cv::LINE_AA);
  };
  // each label under its track's id, as the robot's tracker follows them from frame to frame
  if (s.image_size.area() > 0) {
    for (const vision::Track& track : tracker_.update(s.labels, s.image_size)) {
      if (track.state == vision::TrackState::predicted) continue;
      outline(track.label, cv::Scalar(0, 210, 255), 1);
      const cv::Point at(cvRound(track.label.corners[3].x), cvRound(track.label.corners[3].y) + 12);
      cv::putText(frame, fmt::format("#{}", track.id), at, cv::FONT_HERSHEY_SIMPLEX, 0.35, cv::Scalar(0, 210, 255), 1,
                  cv::LINE_AA);
    }
  }
  if (!s.target_label) return;
  outline(*s.target_label, cv::Scalar(60, 220, 60), 2);
  // the name above the label, or below it when the label is at the top of the view
  const cv::Point2f top = s.target_label->corners[0];
  const std::string name = target_.empty() ? std::string("target") : "target " + target_;
  const int y = top.y > 18.0f ? cvRound(top.y) - 6 : cvRound(s.target_label->corners[3].y) + 16;
  const cv::Point at(std::clamp(cvRound(top.x), 2, std::max(2, frame.cols - 8 * static_cast<int>(name.size()))), y);
  cv::putText(frame, name, at, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(frame, name, at, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(60, 220, 60), 1, cv::LINE_AA);
}

void GraspRecorder::on_cycle(const controllers::GraspSample& s, const cv::Mat* frame) {
  if (frame && video_) {
    cv::Mat annotated = frame->clone();
    draw_labels(annotated, s);
    video_->add(with_strip(annotated, s));
  }
  if (s.lateral_error) {
    error_t_.push_back(s.time);
    error_mm_.push_back(*s.lateral_error * 1000.0);
  }
  if (s.phase != last_phase_) {
    phases_.emplace_back(s.time, controllers::to_string(s.phase));
    last_phase_ = s.phase;
  }
  if (cycle_++ % 5 == 0) {
    t_.push_back(s.time);
    push_.push_back(-s.force.z());
    lateral_.push_back(s.force.x());
    width_.push_back(s.gripper_width * 1000.0);
    depth_.push_back(s.position.z() * 1000.0);
  }
}

void GraspRecorder::finish(const controllers::GraspParameters& p) {
  if (video_ && video_->frames() > 0) {
    video_->finish();
    spdlog::info("video: {} ({}, {} frames at {:g} frames/s)", video_->path().string(), video_->codec(),
                 video_->frames(), frame_rate_);
  }
  if (!plot_dir_ || !started_) return;
  std::filesystem::create_directories(*plot_dir_);
  PlotOptions force;
  force.title = "Wrist force (task frame, contact only)";
  force.x_label = "time (s)";
  force.y_label = "force (N)";
  force.horizontal_lines = {{p.push.law.desired_force, "f*"}};
  force.vertical_lines = phases_;
  write_plot(*plot_dir_ / "force.png",
             {{"push on the books (-f_z)", t_, push_, cv::Scalar(200, 60, 30)},
              {"lateral (f_x)", t_, lateral_, cv::Scalar(40, 150, 40)}},
             force);
  PlotOptions error;
  error.title = "Visual servoing: lateral error of the feature";
  error.x_label = "time (s)";
  error.y_label = "|error| (mm)";
  error.log_y = true;
  error.horizontal_lines = {{2.0, "2 mm"}};
  std::vector<double> magnitude;
  for (double e : error_mm_) magnitude.push_back(std::max(std::abs(e), 1e-3));
  write_plot(*plot_dir_ / "feature_error.png", {{"|s - s*| Z", error_t_, magnitude, cv::Scalar(30, 30, 200)}}, error);
  PlotOptions motion;
  motion.title = "Tool depth past first contact and gripper opening";
  motion.x_label = "time (s)";
  motion.y_label = "mm";
  motion.vertical_lines = phases_;
  write_plot(*plot_dir_ / "motion.png",
             {{"tcp depth (task z)", t_, depth_, cv::Scalar(160, 40, 160)},
              {"gripper opening", t_, width_, cv::Scalar(20, 140, 200)}},
             motion);
}

}  // namespace librarian::app
