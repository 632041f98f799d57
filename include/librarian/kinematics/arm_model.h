#pragma once
/// @file
/// Serial-arm kinematic model read from a URDF through urdfdom.
///
/// The model is read-only once built (the model/data split of MuJoCo and Pinocchio): every
/// algorithm takes the model and the joint positions and returns results, so one model can be
/// shared by many users. It is the kinematics the controllers use on the real robot too.

#include <Eigen/Geometry>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace librarian::kinematics {

/// Limits of one joint, in SI units (rad, rad/s, N m).
struct JointLimits {
  double lower = 0.0;
  double upper = 0.0;
  double velocity = 0.0;
  double effort = 0.0;
};

/// A 6 x N geometric Jacobian: rows 0-2 linear velocity, rows 3-5 angular velocity, both in
/// the model's base frame, for the origin of the chosen frame.
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;

/// The kinematic chain from a base link through the movable joints to every link below them.
class ArmModel {
 public:
  /// Parses URDF text. `base_link` is the frame poses are expressed in; `tip_link` ends the
  /// chain of movable joints (every other frame must hang off this chain).
  /// @throws InputError naming `source_name` when the URDF does not parse, a link is missing,
  ///         or the chain is not serial.
  static ArmModel from_urdf_string(const std::string& urdf_xml, std::string_view base_link, std::string_view tip_link,
                                   std::string_view source_name = "<urdf string>");

  /// Reads and parses a URDF file (see from_urdf_string).
  static ArmModel from_urdf_file(const std::filesystem::path& path, std::string_view base_link,
                                 std::string_view tip_link);

  /// Number of movable joints in the chain.
  int dof() const { return static_cast<int>(joints_.size()); }
  const std::vector<std::string>& joint_names() const { return joint_names_; }
  const std::vector<JointLimits>& limits() const { return limits_; }
  const std::string& base_link() const { return base_link_; }

  /// True when `frame` is a link that forward() can evaluate.
  bool has_frame(std::string_view frame) const;

  /// Pose of `frame` in the base frame. @throws InputError for an unknown frame or a q of
  /// the wrong size.
  Eigen::Isometry3d forward(const Eigen::VectorXd& q, std::string_view frame) const;

  /// Geometric Jacobian of `frame`'s origin (see Jacobian).
  Jacobian jacobian(const Eigen::VectorXd& q, std::string_view frame) const;

  /// Pose of `frame` relative to `reference`, when both lie after the last movable joint or
  /// share the same movable joints (e.g. camera relative to tcp). Independent of q.
  /// @throws InputError when the relative pose would depend on the joints.
  Eigen::Isometry3d fixed_transform(std::string_view reference, std::string_view frame) const;

  /// True when every entry of q lies within its joint limits (inclusive).
  bool within_limits(const Eigen::VectorXd& q) const;

  /// Clamps q into the joint limits.
  Eigen::VectorXd clamp_to_limits(const Eigen::VectorXd& q) const;

 private:
  struct Joint {
    Eigen::Isometry3d origin;  // parent joint's child frame -> this joint's frame at q = 0
    Eigen::Vector3d axis;      // in this joint's frame, unit length
  };
  struct Frame {
    int joint_count = 0;       // how many chain joints precede the frame
    Eigen::Isometry3d offset;  // frame pose in the child frame of joint (joint_count - 1)
  };

  ArmModel() = default;
  const Frame& frame_or_throw(std::string_view frame) const;
  void check_size(const Eigen::VectorXd& q) const;
  // poses of each joint frame (after its rotation) in the base frame
  std::vector<Eigen::Isometry3d> joint_poses(const Eigen::VectorXd& q, int count) const;

  std::string base_link_;
  std::vector<Joint> joints_;
  std::vector<std::string> joint_names_;
  std::vector<JointLimits> limits_;
  std::map<std::string, Frame, std::less<>> frames_;
};

}  // namespace librarian::kinematics
