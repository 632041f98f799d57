// The contract every backend keeps, run against each: the simulator in-process, a mock (the
// fake robot), and the `lcm` backend talking to each of them served on the link in lockstep.

#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <optional>

#include "librarian/bridge/lcm_robot.h"
#include "librarian/bridge/robot_server.h"
#include "librarian/kinematics/librarian_arm.h"
#include "librarian/sim/sim_backend.h"
#include "librarian/tasks/grasp_task.h"
#include "librarian/tasks/robot_session.h"
#include "support/fake_robot.h"
#include "support/served_robot.h"

namespace librarian::bridge {
namespace {

// the robot a contract test drives, and what it needs kept alive
struct Rig {
  std::shared_ptr<testing::FakeWorld> world;
  std::optional<hal::Robot> served;
  std::unique_ptr<testing::ServedRobot> server;
  hal::Robot robot;
  ~Rig() {
    robot.stop();
    if (server) server->stop();
    if (served) served->stop();
  }
};

hal::Robot fake_robot(Rig& rig) {
  rig.world = std::make_shared<testing::FakeWorld>();
  return testing::make_fake_robot(rig.world, kinematics::librarian_arm_model(), tasks::grasp_posture());
}

hal::Robot sim_robot() {
  hal::BackendRegistry registry;
  sim::register_sim_backend(registry);
  return registry.create("sim", YAML::Node(YAML::NodeType::Map));
}

// `served` served in lockstep, and the lcm robot that talks to it
void serve(Rig& rig, hal::Robot served) {
  rig.served.emplace(std::move(served));
  tasks::start_robot(*rig.served);
  RobotServerOptions o;
  o.channel_prefix = testing::unique_channel_prefix();
  o.provider = testing::test_provider();
  o.stepping = Stepping::lockstep;
  rig.server = std::make_unique<testing::ServedRobot>(*rig.served, o);
  rig.robot = make_lcm_robot(rig.server->client_options());
}

struct Backend {
  const char* name;
  std::function<void(Rig&)> make;
};

const Backend kBackends[] = {
    {"mock", [](Rig& r) { r.robot = fake_robot(r); }},
    {"sim", [](Rig& r) { r.robot = sim_robot(); }},
    {"lcm_to_mock", [](Rig& r) { serve(r, fake_robot(r)); }},
    {"lcm_to_sim", [](Rig& r) { serve(r, sim_robot()); }},
};

class BackendContractTest : public ::testing::TestWithParam<Backend> {
 protected:
  void SetUp() override {
    GetParam().make(rig_);
    tasks::start_robot(rig_.robot);
  }
  hal::Robot& robot() { return rig_.robot; }
  // `cycles` control cycles with the arm at `velocity`; false on the first error
  bool drive(const Eigen::VectorXd& velocity, int cycles) {
    const hal::Duration dt(0.002);
    for (int i = 0; i < cycles; ++i) {
      if (robot().read_all(robot().clock->now(), dt) != hal::ReturnStatus::ok ||
          robot().arm->set_velocity_command(velocity) != hal::ReturnStatus::ok ||
          robot().write_all(robot().clock->now(), dt) != hal::ReturnStatus::ok ||
          robot().clock->wait_until(robot().clock->now() + dt) != hal::ReturnStatus::ok)
        return false;
    }
    return robot().read_all(robot().clock->now(), dt) == hal::ReturnStatus::ok;
  }

  Rig rig_;
};

TEST_P(BackendContractTest, StartsWithEveryDeviceReadAndActive) {
  for (hal::HardwareComponent* c : robot().components()) EXPECT_EQ(c->state(), hal::LifecycleState::active);
  ASSERT_EQ(robot().arm->dof(), 7);
  EXPECT_EQ(robot().arm->joint_state().position.size(), 7);
  EXPECT_TRUE(robot().arm->joint_state().position.allFinite());
  EXPECT_EQ(robot().arm->velocity_limits().size(), 7);
}

TEST_P(BackendContractTest, TheClockAdvancesAsWaitedFor) {
  const hal::Time start = robot().clock->now();
  ASSERT_TRUE(drive(Eigen::VectorXd::Zero(7), 25));
  EXPECT_NEAR((robot().clock->now() - start).count(), 0.05, 0.0011);
}

TEST_P(BackendContractTest, AJointVelocityMovesThatJointAlone) {
  const Eigen::VectorXd before = robot().arm->joint_state().position;
  Eigen::VectorXd v = Eigen::VectorXd::Zero(7);
  v[5] = 0.2;
  ASSERT_TRUE(drive(v, 150));
  const Eigen::VectorXd moved = robot().arm->joint_state().position - before;
  // 0.3 s at 0.2 rad/s is 0.06 rad; a servo lags it a little
  EXPECT_GT(moved[5], 0.03);
  EXPECT_LT(moved[5], 0.07);
  for (int j = 0; j < 7; ++j) {
    if (j != 5) {
      EXPECT_LT(std::abs(moved[j]), 0.01) << "joint " << j;
    }
  }
}

TEST_P(BackendContractTest, CommandsBeyondTheLimitsOrNotFiniteAreRefused) {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(7);
  v[0] = std::nan("");
  EXPECT_EQ(robot().arm->set_velocity_command(v), hal::ReturnStatus::error);
  v[0] = 2.0 * robot().arm->velocity_limits()[0];
  EXPECT_EQ(robot().arm->set_velocity_command(v), hal::ReturnStatus::error);
  EXPECT_EQ(robot().base->set_twist_command({std::nan(""), 0.0, 0.0}), hal::ReturnStatus::error);
  EXPECT_EQ(robot().gripper->set_command({1.0, 0.05, 10.0}), hal::ReturnStatus::error);
  // and the robot goes on
  EXPECT_TRUE(drive(Eigen::VectorXd::Zero(7), 5));
}

TEST_P(BackendContractTest, TheCamerasGiveFramesOfTheirCalibratedSize) {
  for (const hal::Readout readout : {hal::Readout::decimated, hal::Readout::full}) {
    ASSERT_EQ(robot().camera->set_readout(readout), hal::ReturnStatus::ok);
    ASSERT_EQ(robot().camera->grab(), hal::ReturnStatus::ok);
    cv::Mat left, right;
    ASSERT_EQ(robot().camera->retrieve(hal::CameraSide::left, left), hal::ReturnStatus::ok);
    ASSERT_EQ(robot().camera->retrieve(hal::CameraSide::right, right), hal::ReturnStatus::ok);
    EXPECT_EQ(left.cols, robot().camera->calibration(readout).left.width);
    EXPECT_EQ(left.rows, robot().camera->calibration(readout).left.height);
    EXPECT_EQ(left.type(), CV_8UC3);
    EXPECT_EQ(right.size(), left.size());
  }
}

TEST_P(BackendContractTest, TheJawsGoWhereTheyAreTold) {
  ASSERT_EQ(robot().gripper->set_command({0.05, 0.1, 20.0}), hal::ReturnStatus::ok);
  ASSERT_TRUE(drive(Eigen::VectorXd::Zero(7), 500));
  EXPECT_NEAR(robot().gripper->gripper_state().width, 0.05, 0.003);
}

TEST_P(BackendContractTest, StoppingTwiceIsSafe) {
  robot().stop();
  robot().stop();
  for (hal::HardwareComponent* c : robot().components()) EXPECT_EQ(c->state(), hal::LifecycleState::inactive);
}

INSTANTIATE_TEST_SUITE_P(Backends, BackendContractTest, ::testing::ValuesIn(kBackends),
                         [](const ::testing::TestParamInfo<Backend>& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace librarian::bridge
