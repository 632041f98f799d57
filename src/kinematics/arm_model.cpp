#include "librarian/kinematics/arm_model.h"

#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "librarian/common/error.h"

namespace librarian::kinematics {
namespace {

Eigen::Isometry3d to_isometry(const urdf::Pose& pose) {
  double x = 0, y = 0, z = 0, w = 1;
  pose.rotation.getQuaternion(x, y, z, w);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  t.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return t;
}

bool is_rotational(const urdf::Joint& joint) {
  return joint.type == urdf::Joint::REVOLUTE || joint.type == urdf::Joint::CONTINUOUS;
}

}  // namespace

ArmModel ArmModel::from_urdf_string(const std::string& urdf_xml, std::string_view base_link, std::string_view tip_link,
                                    std::string_view source_name) {
  const std::string where(source_name);
  const urdf::ModelInterfaceSharedPtr urdf_model = urdf::parseURDF(urdf_xml);
  if (!urdf_model) throw InputError(where + ": not a valid URDF (urdfdom could not parse it)");
  const auto base = urdf_model->getLink(std::string(base_link));
  const auto tip = urdf_model->getLink(std::string(tip_link));
  if (!base) throw InputError(where + ": no link named '" + std::string(base_link) + "'");
  if (!tip) throw InputError(where + ": no link named '" + std::string(tip_link) + "'");

  // walk from the tip to the base to find the chain's joints
  std::vector<urdf::JointConstSharedPtr> path;
  for (auto link = tip; link != base;) {
    const auto joint = link->parent_joint;
    if (!joint) {
      throw InputError(where + ": link '" + std::string(tip_link) + "' is not below '" + std::string(base_link) + "'");
    }
    path.push_back(joint);
    link = urdf_model->getLink(joint->parent_link_name);
  }

  ArmModel model;
  model.base_link_ = std::string(base_link);
  // pending fixed transform accumulated since the last movable joint
  Eigen::Isometry3d pending = Eigen::Isometry3d::Identity();
  model.frames_[model.base_link_] = Frame{0, pending};
  for (auto it = path.rbegin(); it != path.rend(); ++it) {
    const urdf::Joint& joint = **it;
    pending = pending * to_isometry(joint.parent_to_joint_origin_transform);
    if (joint.type == urdf::Joint::FIXED) {
      model.frames_[joint.child_link_name] = Frame{model.dof(), pending};
      continue;
    }
    if (!is_rotational(joint)) {
      throw InputError(where + ": joint '" + joint.name +
                       "' is not revolute, continuous or fixed; only those are supported");
    }
    const Eigen::Vector3d axis(joint.axis.x, joint.axis.y, joint.axis.z);
    if (axis.norm() < 1e-9) throw InputError(where + ": joint '" + joint.name + "' has no axis");
    model.joints_.push_back(Joint{pending, axis.normalized()});
    model.joint_names_.push_back(joint.name);
    JointLimits limits{-M_PI, M_PI, 0.0, 0.0};
    if (joint.limits) {
      limits = {joint.limits->lower, joint.limits->upper, joint.limits->velocity, joint.limits->effort};
    }
    if (joint.type == urdf::Joint::CONTINUOUS) {
      limits.lower = -std::numeric_limits<double>::infinity();
      limits.upper = std::numeric_limits<double>::infinity();
    }
    model.limits_.push_back(limits);
    pending = Eigen::Isometry3d::Identity();
    model.frames_[joint.child_link_name] = Frame{model.dof(), pending};
  }

  // every other link whose path to the chain is fixed joints only becomes a frame too
  std::vector<urdf::LinkSharedPtr> links;
  urdf_model->getLinks(links);
  for (const auto& link : links) {
    if (model.frames_.count(link->name) != 0) continue;
    Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();
    for (urdf::LinkConstSharedPtr current = link; current && current->parent_joint;) {
      const auto joint = current->parent_joint;
      if (joint->type != urdf::Joint::FIXED) break;
      offset = to_isometry(joint->parent_to_joint_origin_transform) * offset;
      const auto found = model.frames_.find(joint->parent_link_name);
      if (found != model.frames_.end()) {
        model.frames_[link->name] = Frame{found->second.joint_count, found->second.offset * offset};
        break;
      }
      current = urdf_model->getLink(joint->parent_link_name);
    }
  }
  return model;
}

ArmModel ArmModel::from_urdf_file(const std::filesystem::path& path, std::string_view base_link,
                                  std::string_view tip_link) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot open URDF file");
  std::ostringstream text;
  text << in.rdbuf();
  return from_urdf_string(text.str(), base_link, tip_link, path.string());
}

bool ArmModel::has_frame(std::string_view frame) const { return frames_.find(frame) != frames_.end(); }

const ArmModel::Frame& ArmModel::frame_or_throw(std::string_view frame) const {
  const auto found = frames_.find(frame);
  if (found == frames_.end()) {
    throw InputError("kinematics: no frame named '" + std::string(frame) + "' on the arm chain");
  }
  return found->second;
}

void ArmModel::check_size(const Eigen::VectorXd& q) const {
  if (q.size() != dof()) {
    throw InputError("kinematics: joint vector has " + std::to_string(q.size()) + " entries, the arm has " +
                     std::to_string(dof()) + " joints");
  }
}

std::vector<Eigen::Isometry3d> ArmModel::joint_poses(const Eigen::VectorXd& q, int count) const {
  std::vector<Eigen::Isometry3d> poses;
  poses.reserve(static_cast<size_t>(count));
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (int i = 0; i < count; ++i) {
    const Joint& joint = joints_[static_cast<size_t>(i)];
    pose = pose * joint.origin * Eigen::AngleAxisd(q[i], joint.axis);
    poses.push_back(pose);
  }
  return poses;
}

Eigen::Isometry3d ArmModel::forward(const Eigen::VectorXd& q, std::string_view frame) const {
  check_size(q);
  const Frame& f = frame_or_throw(frame);
  const auto poses = joint_poses(q, f.joint_count);
  return f.joint_count == 0 ? f.offset : poses.back() * f.offset;
}

Jacobian ArmModel::jacobian(const Eigen::VectorXd& q, std::string_view frame) const {
  check_size(q);
  const Frame& f = frame_or_throw(frame);
  const auto poses = joint_poses(q, f.joint_count);
  const Eigen::Vector3d point = (f.joint_count == 0 ? f.offset : poses.back() * f.offset).translation();
  Jacobian jac = Jacobian::Zero(6, dof());
  for (int i = 0; i < f.joint_count; ++i) {
    const Eigen::Isometry3d& pose = poses[static_cast<size_t>(i)];
    const Eigen::Vector3d axis = pose.linear() * joints_[static_cast<size_t>(i)].axis;
    jac.block<3, 1>(0, i) = axis.cross(point - pose.translation());
    jac.block<3, 1>(3, i) = axis;
  }
  return jac;
}

Eigen::Isometry3d ArmModel::fixed_transform(std::string_view reference, std::string_view frame) const {
  const Frame& a = frame_or_throw(reference);
  const Frame& b = frame_or_throw(frame);
  if (a.joint_count != b.joint_count) {
    throw InputError("kinematics: the pose of '" + std::string(frame) + "' relative to '" + std::string(reference) +
                     "' depends on the joints");
  }
  return a.offset.inverse() * b.offset;
}

bool ArmModel::within_limits(const Eigen::VectorXd& q) const {
  check_size(q);
  for (int i = 0; i < dof(); ++i) {
    const JointLimits& l = limits_[static_cast<size_t>(i)];
    if (q[i] < l.lower || q[i] > l.upper) return false;
  }
  return true;
}

Eigen::VectorXd ArmModel::clamp_to_limits(const Eigen::VectorXd& q) const {
  check_size(q);
  Eigen::VectorXd clamped = q;
  for (int i = 0; i < dof(); ++i) {
    const JointLimits& l = limits_[static_cast<size_t>(i)];
    clamped[i] = std::clamp(q[i], l.lower, l.upper);
  }
  return clamped;
}

}  // namespace librarian::kinematics
