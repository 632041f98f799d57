#pragma once
/// @file
/// A grasp recorded for people: the left camera's video (over an outside view of the robot
/// when the referee gives one) with a strip of the wrist's push and the phase beneath, and
/// plots of the wrist force, the visual servo's error and the tool's motion. It watches the episode through the task's
/// observer interface, so it records a real robot's grasp as well as a simulated one.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <opencv2/core.hpp>
#include <utility>
#include <vector>

#include "librarian/app/video_writer.h"
#include "librarian/controllers/book_grasp.h"
#include "librarian/tasks/grasp_task.h"
#include "librarian/vision/label_tracker.h"

namespace librarian::app {

class GraspRecorder final : public tasks::GraspTaskObserver {
 public:
  /// `plot_dir`: where force.png, feature_error.png and motion.png go (created if missing);
  /// `video`: an .mp4 or .avi file of the left camera at `frame_rate` frames/s. Either may be
  /// absent. Nothing is written before finish(). @throws InputError for a plot folder that is
  /// a file, a video of another type, or either where no folder could be made or written.
  GraspRecorder(std::optional<std::filesystem::path> plot_dir, std::optional<std::filesystem::path> video,
                double frame_rate);

  /// The book sought, written beside its label in the video (the call number as asked).
  void set_target(std::string call_number) { target_ = std::move(call_number); }

  /// Keeps the reading view, its labels outlined with their readings and the target's
  /// highlighted: the video's first two seconds.
  void on_target_identified(const cv::Mat& view, const std::vector<vision::LabelQuad>& labels,
                            const std::vector<std::string>& readings, std::size_t target) override;
  void on_grasp_start(const cv::Mat& first_view) override;
  void on_cycle(const controllers::GraspSample& sample, const cv::Mat* frame) override;

  /// Closes the video (when it has frames) and, when the grasp started, writes the plots with
  /// `parameters`' f*.
  void finish(const controllers::GraspParameters& parameters);

 private:
  static constexpr int kStripHeight = 80;        // px, the force strip under each frame
  static constexpr double kStripSeconds = 10.0;  // s of force the strip shows
  static constexpr double kStripNewtons = 30.0;  // N at the strip's top
  // `frame` over a strip with the push on the wrist so far and the cycle's phase
  cv::Mat with_strip(const cv::Mat& frame, const controllers::GraspSample& sample) const;
  // the frame's labels as the robot segmented them, the target's highlighted and named
  void draw_labels(cv::Mat& frame, const controllers::GraspSample& sample);

  std::optional<std::filesystem::path> plot_dir_;
  std::optional<std::filesystem::path> video_path_;
  double frame_rate_;
  std::unique_ptr<VideoFile> video_;
  cv::Mat reading_view_;          // annotated, until the video starts
  vision::LabelTracker tracker_;  // the ids of the labels in the grasp's frames
  // the samples the plots show
  std::vector<double> t_, push_, lateral_, width_, depth_, error_t_, error_mm_;
  std::vector<std::pair<double, std::string>> phases_;
  bool started_ = false;
  controllers::GraspPhase last_phase_ = controllers::GraspPhase::reach;
  int cycle_ = 0;
  std::string target_;
};

}  // namespace librarian::app
