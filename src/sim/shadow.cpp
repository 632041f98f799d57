#include "librarian/sim/shadow.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "librarian/common/error.h"
#include "librarian/common/units.h"

namespace librarian::sim {
namespace {

bool starts_with(const std::string& text, const char* prefix) { return text.rfind(prefix, 0) == 0; }

// the state `horizon` seconds on at its velocities
FollowedState extrapolated(const FollowedState& s, double horizon) {
  FollowedState p = s;
  const double c = std::cos(s.base[2]), sn = std::sin(s.base[2]);
  p.base += horizon * Eigen::Vector3d(c * s.base_twist[0] - sn * s.base_twist[1],
                                      sn * s.base_twist[0] + c * s.base_twist[1], s.base_twist[2]);
  if (s.joint_velocities.size() == s.joints.size()) p.joints += horizon * s.joint_velocities;
  return p;
}

}  // namespace

FreeView outside_view(const Eigen::Vector3d& base) {
  FreeView view;
  const double yaw = base[2];
  view.lookat = Eigen::Vector3d(base[0] + 0.7 * std::cos(yaw), base[1] + 0.7 * std::sin(yaw), 0.9);
  view.distance = 2.0;
  view.azimuth = units::degrees(yaw) - 30.0;  // the direction it looks in: ahead, and to the right
  view.elevation = -18.0;
  return view;
}

cv::Mat camera_over_outside(const cv::Mat& camera, Renderer& renderer, Data& data, const FreeView& view) {
  cv::Mat outside = renderer.render(data, view);
  if (outside.cols != camera.cols)
    cv::resize(outside, outside, cv::Size(camera.cols, camera.cols * outside.rows / outside.cols));
  cv::Mat both;
  cv::vconcat(camera, outside, both);
  return both;
}

bool is_grasp_contact(const std::string& robot_geom, const std::string& world_geom) {
  const bool tool = starts_with(robot_geom, "nail_") || starts_with(robot_geom, "finger_");
  const bool book = starts_with(world_geom, "book_") || starts_with(world_geom, "label_");
  return tool && book;
}

Shadow::Shadow(std::shared_ptr<SimSession> session, double horizon) : session_(std::move(session)), horizon_(horizon) {
  if (!(horizon >= 0.0 && horizon <= 2.0)) throw InputError("shadow: the prediction horizon must be in [0, 2] s");
  left_camera_ = session_->world().model().id(mjOBJ_CAMERA, "camera_left");
}

std::vector<PredictedCollision> Shadow::follow(const FollowedState& state) {
  RobotWorld& world = session_->world();
  // where the motion is heading first, then where the robot is
  const FollowedState ahead = extrapolated(state, horizon_);
  world.pose_robot(ahead.base, ahead.joints, state.gripper_width);
  std::set<std::pair<std::string, std::string>> now;
  std::vector<PredictedCollision> fresh;
  for (const auto& contact : world.robot_contacts()) {
    if (is_grasp_contact(contact.first, contact.second)) continue;
    now.insert(contact);
    if (!colliding_.count(contact) && now.size() <= 64) fresh.push_back({state.time, contact.first, contact.second});
  }
  colliding_ = std::move(now);
  world.pose_robot(state.base, state.joints, state.gripper_width);
  last_ = state;
  return fresh;
}

cv::Mat Shadow::frame() {
  Renderer& renderer = session_->renderer();
  const cv::Mat left = renderer.render(session_->world().data(), left_camera_);
  return camera_over_outside(left, renderer, session_->world().data(), outside_view(last_.base));
}

}  // namespace librarian::sim
