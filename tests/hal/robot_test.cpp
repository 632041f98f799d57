#include "librarian/hal/robot.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "librarian/common/error.h"

namespace librarian::hal {
namespace {

// an arm that echoes commands into its state, for tests without hardware
class EchoArm final : public Arm {
 public:
  EchoArm() : Arm("echo arm") {
    names_ = {"j1", "j2"};
    limits_ = Eigen::Vector2d(1.0, 1.0);
    state_.position = state_.velocity = state_.effort = Eigen::Vector2d::Zero();
    command_ = Eigen::Vector2d::Zero();
  }
  const std::vector<std::string>& joint_names() const override { return names_; }
  const Eigen::VectorXd& velocity_limits() const override { return limits_; }
  const JointState& joint_state() const override { return state_; }
  ReturnStatus set_velocity_command(const Eigen::VectorXd& v) override {
    if (v.size() != 2) return ReturnStatus::error;
    command_ = v;
    return ReturnStatus::ok;
  }
  bool fail_reads = false;

 protected:
  ReturnStatus on_read(Time now, Duration) override {
    state_.stamp = now;
    return fail_reads ? ReturnStatus::error : ReturnStatus::ok;
  }
  ReturnStatus on_write(Time, Duration period) override {
    state_.velocity = command_;
    state_.position += command_ * period.count();
    return ReturnStatus::ok;
  }

 private:
  std::vector<std::string> names_;
  Eigen::VectorXd limits_;
  Eigen::VectorXd command_;
  JointState state_;
};

TEST(RobotTest, StartsReadsWritesAndStopsItsDevices) {
  Robot robot;
  robot.arm = std::make_unique<EchoArm>();
  ASSERT_EQ(robot.components().size(), 1u);
  robot.start();
  EXPECT_EQ(robot.arm->state(), LifecycleState::active);
  EXPECT_EQ(robot.arm->set_velocity_command(Eigen::Vector2d(0.5, -0.5)), ReturnStatus::ok);
  EXPECT_EQ(robot.write_all(Time(0.0), Duration(0.1)), ReturnStatus::ok);
  EXPECT_EQ(robot.read_all(Time(0.1), Duration(0.1)), ReturnStatus::ok);
  EXPECT_TRUE(robot.arm->joint_state().position.isApprox(Eigen::Vector2d(0.05, -0.05)));
  robot.stop();
  EXPECT_EQ(robot.arm->state(), LifecycleState::inactive);
}

TEST(RobotTest, ReadAllNamesTheFailingDevice) {
  Robot robot;
  auto arm = std::make_unique<EchoArm>();
  arm->fail_reads = true;
  robot.arm = std::move(arm);
  robot.start();
  std::string failed;
  EXPECT_EQ(robot.read_all(Time(0.0), Duration(0.002), &failed), ReturnStatus::error);
  EXPECT_EQ(failed, "echo arm");
}

TEST(BackendRegistryTest, CreatesByNameAndListsTheKnownOnes) {
  BackendRegistry registry;
  int made = 0;
  std::string source_seen;
  registry.add("mock", [&](const YAML::Node&, const std::string& source) {
    ++made;
    source_seen = source;
    Robot robot;
    robot.arm = std::make_unique<EchoArm>();
    return robot;
  });
  EXPECT_EQ(registry.names(), std::vector<std::string>{"mock"});
  EXPECT_TRUE(registry.has("mock"));
  EXPECT_FALSE(registry.has("lcm"));
  Robot robot = registry.create("mock", YAML::Node(), "robot.yaml");
  EXPECT_EQ(made, 1);
  EXPECT_EQ(source_seen, "robot.yaml");
  EXPECT_NE(robot.arm, nullptr);
  try {
    registry.create("lcm", YAML::Node());
    FAIL() << "an unknown backend must throw";
  } catch (const InputError& e) {  // a name the user gave: bad input
    EXPECT_THAT(e.what(), ::testing::HasSubstr("unknown robot backend 'lcm' (registered: mock)"));
  }
  EXPECT_THROW(registry.add("mock", [](const YAML::Node&, const std::string&) { return Robot{}; }), SetupError);
}

}  // namespace
}  // namespace librarian::hal
