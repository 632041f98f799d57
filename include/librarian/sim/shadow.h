#pragma once
/// @file
/// The shadow twin: the simulated world posed where a real robot reports it is (nothing
/// simulated), rendered from the robot's camera and from outside, and checked for the
/// collisions the robot's motion is heading into.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "librarian/sim/renderer.h"
#include "librarian/sim/sim_backend.h"

namespace librarian::sim {

/// What a robot reports of itself, as the shadow follows it.
struct FollowedState {
  double time = 0.0;                                     ///< s, the robot's clock
  Eigen::Vector3d base = Eigen::Vector3d::Zero();        ///< x, y (m), yaw (rad): its odometry, in the scene's frame
  Eigen::Vector3d base_twist = Eigen::Vector3d::Zero();  ///< vx, vy (m/s, the base's frame), wz (rad/s)
  Eigen::VectorXd joints;                                ///< rad
  Eigen::VectorXd joint_velocities;                      ///< rad/s
  double gripper_width = 0.0;                            ///< m
};

/// A contact the motion is heading into: the robot's geom, the world's, and when it was seen.
struct PredictedCollision {
  double time = 0.0;  ///< s, the robot's clock when it was predicted
  std::string robot_geom;
  std::string world_geom;
};

/// The outside view of a robot whose base is at `base` (x, y, yaw): from behind its left
/// shoulder, toward the shelf it faces.
FreeView outside_view(const Eigen::Vector3d& base);

/// `camera` over the world seen from `view`, rendered by `renderer` (the camera's size).
cv::Mat camera_over_outside(const cv::Mat& camera, Renderer& renderer, Data& data, const FreeView& view);

/// Whether a contact is the grasp's own work (a nail or finger plate on a book or its label)
/// rather than a collision.
bool is_grasp_contact(const std::string& robot_geom, const std::string& world_geom);

class Shadow {
 public:
  /// Follows into `session`'s world, predicting `horizon` (s, in [0, 2]) ahead.
  /// @throws InputError for a horizon out of range.
  Shadow(std::shared_ptr<SimSession> session, double horizon);

  /// Poses the world at `state`, and returns the collisions that are new at the pose the
  /// motion reaches `horizon` later (each pair once until it ends). @throws InputError for a
  /// state of the wrong size or not finite.
  std::vector<PredictedCollision> follow(const FollowedState& state);

  /// The left camera's view over an outside view of the robot, at the current pose: twice the
  /// camera's height. @throws RuntimeError when GL fails.
  cv::Mat frame();

 private:
  std::shared_ptr<SimSession> session_;
  double horizon_;
  int left_camera_ = -1;
  FollowedState last_;
  std::set<std::pair<std::string, std::string>> colliding_;
};

}  // namespace librarian::sim
