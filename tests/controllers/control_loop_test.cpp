#include "librarian/controllers/control_loop.h"

#include <gtest/gtest.h>

namespace librarian::controllers {
namespace {

// a fake robot: an arm that integrates its commands and a clock that jumps to each deadline
class FakeClock final : public hal::Clock {
 public:
  hal::Time now() const override { return now_; }
  hal::ReturnStatus wait_until(hal::Time time) override {
    if (time > now_) now_ = time;
    return hal::ReturnStatus::ok;
  }

 private:
  hal::Time now_{0.0};
};

class IntegratingArm final : public hal::Arm {
 public:
  explicit IntegratingArm(const hal::Clock& clock) : hal::Arm("integrating arm"), clock_(clock) {
    names_ = {"a", "b"};
    limits_ = Eigen::Vector2d(1.0, 1.0);
    state_.position = state_.velocity = state_.effort = Eigen::Vector2d::Zero();
    command_ = Eigen::Vector2d::Zero();
  }
  const std::vector<std::string>& joint_names() const override { return names_; }
  const Eigen::VectorXd& velocity_limits() const override { return limits_; }
  const hal::JointState& joint_state() const override { return state_; }
  hal::ReturnStatus set_velocity_command(const Eigen::VectorXd& v) override {
    if (v.size() != 2 || (v.cwiseAbs() - limits_).maxCoeff() > 0) return hal::ReturnStatus::error;
    command_ = v;
    return hal::ReturnStatus::ok;
  }
  int writes = 0;
  bool fail_writes = false;
  Eigen::VectorXd last_written = Eigen::Vector2d::Zero();

 protected:
  hal::ReturnStatus on_read(hal::Time, hal::Duration) override {
    const double dt = (clock_.now() - last_).count();
    state_.position += state_.velocity * dt;
    last_ = clock_.now();
    state_.stamp = last_;
    return hal::ReturnStatus::ok;
  }
  hal::ReturnStatus on_write(hal::Time, hal::Duration) override {
    ++writes;
    state_.velocity = command_;
    last_written = command_;
    return fail_writes ? hal::ReturnStatus::error : hal::ReturnStatus::ok;
  }

 private:
  const hal::Clock& clock_;
  std::vector<std::string> names_;
  Eigen::VectorXd limits_;
  Eigen::VectorXd command_;
  hal::JointState state_;
  hal::Time last_{0.0};
};

struct FakeRobot {
  FakeRobot() {
    auto clock = std::make_unique<FakeClock>();
    auto arm = std::make_unique<IntegratingArm>(*clock);
    arm_ = arm.get();
    robot.clock = std::move(clock);
    robot.arm = std::move(arm);
    robot.start();
  }
  hal::Robot robot;
  IntegratingArm* arm_ = nullptr;
};

TEST(ControlLoopTest, CallsBackEveryPeriodUntilDone) {
  FakeRobot fake;
  std::vector<double> times;
  const LoopResult result = run_arm_velocity_loop(
      fake.robot,
      [&](const hal::JointState&, double elapsed) -> std::optional<Eigen::VectorXd> {
        times.push_back(elapsed);
        if (times.size() == 10) return std::nullopt;
        return Eigen::Vector2d(0.5, -0.5);
      },
      0.002, 1.0);
  EXPECT_TRUE(result.ok());
  EXPECT_EQ(result.cycles, 9);
  ASSERT_EQ(times.size(), 10u);
  EXPECT_NEAR(times[9] - times[0], 9 * 0.002, 1e-12);
  EXPECT_TRUE(fake.robot.arm->joint_state().position.isApprox(Eigen::Vector2d(0.009, -0.009), 1e-9));
  EXPECT_EQ(fake.arm_->last_written, Eigen::Vector2d::Zero());  // stopped at the end
}

TEST(ControlLoopTest, TimeoutStopsTheArm) {
  FakeRobot fake;
  const LoopResult result = run_arm_velocity_loop(
      fake.robot,
      [](const hal::JointState&, double) { return std::optional<Eigen::VectorXd>(Eigen::Vector2d(0.1, 0.1)); }, 0.002,
      0.05);
  EXPECT_EQ(result.outcome, LoopOutcome::timed_out);
  EXPECT_NEAR(result.duration, 0.05, 0.003);
  EXPECT_EQ(fake.arm_->last_written, Eigen::Vector2d::Zero());
}

TEST(ControlLoopTest, RejectedCommandAndFailedWriteEndTheLoop) {
  FakeRobot fake;
  const LoopResult rejected = run_arm_velocity_loop(
      fake.robot,
      [](const hal::JointState&, double) { return std::optional<Eigen::VectorXd>(Eigen::Vector2d(9.0, 0.0)); }, 0.002,
      1.0);
  EXPECT_EQ(rejected.outcome, LoopOutcome::rejected_command);
  fake.arm_->fail_writes = true;
  const LoopResult failed = run_arm_velocity_loop(
      fake.robot,
      [](const hal::JointState&, double) { return std::optional<Eigen::VectorXd>(Eigen::Vector2d(0.1, 0.0)); }, 0.002,
      1.0);
  EXPECT_EQ(failed.outcome, LoopOutcome::device_error);
  EXPECT_EQ(failed.detail, "write failed on integrating arm");
}

}  // namespace
}  // namespace librarian::controllers
