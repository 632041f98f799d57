#pragma once
/// @file
/// A simulated fetch filmed for people: every `period` of simulated time, the world seen from
/// behind the robot over the last image its camera grabbed, with the simulated time and what
/// the robot was doing. It watches the simulation's clock (RobotWorld::set_after_advance) and
/// the episode's observers; what it films goes to a sink (a video file).

#include <functional>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "librarian/sim/sim_backend.h"
#include "librarian/tasks/grasp_task.h"
#include "librarian/tasks/shelf_reading.h"

namespace librarian::evaluation {

class FetchFilm final : public tasks::ShelfReadingObserver, public tasks::GraspTaskObserver {
 public:
  using FrameSink = std::function<void(const cv::Mat&)>;

  /// Films `session`'s world from now until destruction, a frame each `period` s of simulated
  /// time (in [0.02, 10]) to `sink`; views are passed on to `views` (may be null).
  /// @throws InputError for a period out of range.
  FetchFilm(std::shared_ptr<sim::SimSession> session, FrameSink sink, double period = 0.2,
            tasks::ShelfReadingObserver* views = nullptr);
  ~FetchFilm() override;
  FetchFilm(const FetchFilm&) = delete;
  FetchFilm& operator=(const FetchFilm&) = delete;

  void on_view(const std::string& name, const cv::Mat& left) override;
  void on_grasp_start(const cv::Mat& first_view) override;
  void on_cycle(const controllers::GraspSample& sample, const cv::Mat* frame) override;

  int frames() const { return frames_; }

 private:
  void on_advance();
  cv::Mat compose();

  std::shared_ptr<sim::SimSession> session_;
  FrameSink sink_;
  double period_;
  tasks::ShelfReadingObserver* views_;
  double next_ = 0.0;                                    // s, simulated: when the next frame is due
  cv::Mat camera_;                                       // the last image the camera grabbed
  std::string doing_;                                    // what the robot was doing then
  Eigen::Vector3d last_base_ = Eigen::Vector3d::Zero();  // the base's true pose at the last frame
  int frames_ = 0;
};

}  // namespace librarian::evaluation
