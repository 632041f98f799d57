#pragma once
/// @file
/// A simulated grasp's frames with an outside view of the robot beneath the camera's: what a
/// viewer of the video needs to tell what happens, seen from where no robot's camera is.

#include <memory>

#include "librarian/sim/sim_backend.h"
#include "librarian/tasks/grasp_task.h"

namespace librarian::evaluation {

/// Passes the episode on to `inner` with every frame (the reading view and the first view
/// too) the left camera unscaled over the simulated world seen from outside
/// (sim::outside_view of the robot's true base) at the camera's width: an image's points keep
/// their coordinates. Everything else is passed on as it is.
class OutsideViewFrames final : public tasks::GraspTaskObserver {
 public:
  OutsideViewFrames(std::shared_ptr<sim::SimSession> session, tasks::GraspTaskObserver* inner);

  void on_target_identified(const cv::Mat& view, const std::vector<vision::LabelQuad>& labels,
                            const std::vector<std::string>& readings, std::size_t target) override;
  void on_approach_planned(const vision::PlaneEstimate& plane, const Eigen::Isometry3d& base_T_task) override;
  void on_approach_reached() override;
  void on_grasp_start(const cv::Mat& first_view) override;
  void on_cycle(const controllers::GraspSample& sample, const cv::Mat* frame) override;

 private:
  cv::Mat with_outside(const cv::Mat& camera) const;

  std::shared_ptr<sim::SimSession> session_;
  tasks::GraspTaskObserver* inner_;
};

}  // namespace librarian::evaluation
