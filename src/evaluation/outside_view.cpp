#include "librarian/evaluation/outside_view.h"

#include "librarian/sim/shadow.h"

namespace librarian::evaluation {

OutsideViewFrames::OutsideViewFrames(std::shared_ptr<sim::SimSession> session, tasks::GraspTaskObserver* inner)
    : session_(std::move(session)), inner_(inner) {}

void OutsideViewFrames::on_target_identified(const cv::Mat& view, const std::vector<vision::LabelQuad>& labels,
                                             const std::vector<std::string>& readings, std::size_t target) {
  if (inner_) inner_->on_target_identified(with_outside(view), labels, readings, target);
}

void OutsideViewFrames::on_approach_planned(const vision::PlaneEstimate& plane, const Eigen::Isometry3d& base_T_task) {
  if (inner_) inner_->on_approach_planned(plane, base_T_task);
}

void OutsideViewFrames::on_approach_reached() {
  if (inner_) inner_->on_approach_reached();
}

void OutsideViewFrames::on_grasp_start(const cv::Mat& first_view) {
  if (inner_) inner_->on_grasp_start(with_outside(first_view));
}

void OutsideViewFrames::on_cycle(const controllers::GraspSample& sample, const cv::Mat* frame) {
  if (!inner_) return;
  if (!frame) {
    inner_->on_cycle(sample, nullptr);
    return;
  }
  const cv::Mat both = with_outside(*frame);
  inner_->on_cycle(sample, &both);
}

cv::Mat OutsideViewFrames::with_outside(const cv::Mat& camera) const {
  sim::RobotWorld& world = session_->world();
  return sim::camera_over_outside(camera, session_->renderer(), world.data(), sim::outside_view(world.base_pose()));
}

}  // namespace librarian::evaluation
