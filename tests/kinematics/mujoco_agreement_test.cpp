// The kinematics the controllers use (URDF through urdfdom) and the simulated robot (MJCF in
// MuJoCo) must be the same robot: poses agree to 1e-6 m and 1e-6 rad everywhere.

#include <gtest/gtest.h>

#include <random>

#include "librarian/common/embedded_resources.h"
#include "librarian/kinematics/librarian_arm.h"
#include "librarian/sim/robot_world.h"

namespace librarian {
namespace {

double rotation_angle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

TEST(MujocoAgreementTest, ForwardKinematicsAndJacobianMatchMujocoOver1000Configurations) {
  const kinematics::ArmModel arm = kinematics::librarian_arm_model();
  const auto model = sim::Model::from_xml("librarian_robot.xml", std::string(resources::robot_mjcf()), {}, "robot");
  sim::RobotWorld world(model);
  const mjModel* m = model->get();
  const int base_body = model->id(mjOBJ_BODY, "base");
  struct Pair {
    const char* frame;
    std::function<Eigen::Isometry3d()> mujoco_pose;
  };
  const std::vector<Pair> pairs = {
      {kinematics::frames::kTcp, [&] { return world.site_pose(model->id(mjOBJ_SITE, "tcp")); }},
      {kinematics::frames::kCamera, [&] { return world.site_pose(model->id(mjOBJ_SITE, "camera")); }},
      {kinematics::frames::kWristSensor, [&] { return world.site_pose(model->id(mjOBJ_SITE, "ft_frame")); }},
      {kinematics::frames::kFlange, [&] { return world.site_pose(model->id(mjOBJ_SITE, "flange")); }},
      {kinematics::frames::kLeftOptical,
       [&] { return world.camera_optical_pose(model->id(mjOBJ_CAMERA, "camera_left")); }},
      {kinematics::frames::kRightOptical,
       [&] { return world.camera_optical_pose(model->id(mjOBJ_CAMERA, "camera_right")); }},
  };
  std::mt19937_64 rng(1000);
  double worst_position = 0.0, worst_angle = 0.0, worst_jacobian = 0.0;
  std::vector<mjtNum> jacp(3 * static_cast<size_t>(m->nv)), jacr(3 * static_cast<size_t>(m->nv));
  const int tcp_site = model->id(mjOBJ_SITE, "tcp");
  for (int trial = 0; trial < 1000; ++trial) {
    Eigen::VectorXd q(7);
    for (int i = 0; i < 7; ++i) {
      q[i] = std::uniform_real_distribution<double>(arm.limits()[i].lower, arm.limits()[i].upper)(rng);
    }
    const Eigen::Vector3d base(std::uniform_real_distribution<double>(-2, 2)(rng),
                               std::uniform_real_distribution<double>(-2, 2)(rng),
                               std::uniform_real_distribution<double>(-M_PI, M_PI)(rng));
    world.set_start(base, q, 0.02);
    const Eigen::Isometry3d world_T_base = world.body_pose(base_body);
    for (const Pair& pair : pairs) {
      const Eigen::Isometry3d expected = world_T_base.inverse() * pair.mujoco_pose();
      const Eigen::Isometry3d actual = arm.forward(q, pair.frame);
      worst_position = std::max(worst_position, (expected.translation() - actual.translation()).norm());
      worst_angle = std::max(worst_angle, rotation_angle(expected.linear(), actual.linear()));
    }
    // MuJoCo's Jacobian of the tcp site, arm columns, rotated into the base frame
    mj_jacSite(m, world.data().get(), jacp.data(), jacr.data(), tcp_site);
    const kinematics::Jacobian jac = arm.jacobian(q, kinematics::frames::kTcp);
    for (int i = 0; i < 7; ++i) {
      const int dof = m->jnt_dofadr[model->id(mjOBJ_JOINT, arm.joint_names()[i])];
      Eigen::Vector3d v, w;
      for (int r = 0; r < 3; ++r) {
        v[r] = jacp[static_cast<size_t>(r * m->nv + dof)];
        w[r] = jacr[static_cast<size_t>(r * m->nv + dof)];
      }
      const Eigen::Matrix3d base_R_world = world_T_base.linear().transpose();
      worst_jacobian = std::max(worst_jacobian, (base_R_world * v - jac.block<3, 1>(0, i)).norm());
      worst_jacobian = std::max(worst_jacobian, (base_R_world * w - jac.block<3, 1>(3, i)).norm());
    }
  }
  EXPECT_LT(worst_position, 1e-6);
  EXPECT_LT(worst_angle, 1e-6);
  EXPECT_LT(worst_jacobian, 1e-6);
  RecordProperty("worst_position_m", std::to_string(worst_position));
  RecordProperty("worst_angle_rad", std::to_string(worst_angle));
}

TEST(MujocoAgreementTest, JointLimitsAndNamesMatch) {
  const kinematics::ArmModel arm = kinematics::librarian_arm_model();
  const auto model = sim::Model::from_xml("librarian_robot.xml", std::string(resources::robot_mjcf()), {}, "robot");
  const mjModel* m = model->get();
  for (int i = 0; i < arm.dof(); ++i) {
    const int joint = model->id(mjOBJ_JOINT, arm.joint_names()[i]);
    EXPECT_TRUE(m->jnt_limited[joint]);
    EXPECT_DOUBLE_EQ(m->jnt_range[2 * joint], arm.limits()[i].lower);
    EXPECT_DOUBLE_EQ(m->jnt_range[2 * joint + 1], arm.limits()[i].upper);
    const int actuator = mj_name2id(m, mjOBJ_ACTUATOR, arm.joint_names()[i].c_str());
    ASSERT_GE(actuator, 0);
    EXPECT_DOUBLE_EQ(m->actuator_ctrlrange[2 * actuator + 1], arm.limits()[i].effort) << arm.joint_names()[i];
  }
}

}  // namespace
}  // namespace librarian
