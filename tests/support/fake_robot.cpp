#include "support/fake_robot.h"

#include <chrono>
#include <cmath>
#include <thread>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "librarian/hal/command_checks.h"

namespace librarian::testing {
namespace {

class FakeArm final : public hal::Arm {
 public:
  FakeArm(const kinematics::ArmModel& arm, const Eigen::VectorXd& q) : hal::Arm("fake arm"), names_(arm.joint_names()) {
    limits_.resize(static_cast<Eigen::Index>(arm.limits().size()));
    for (std::size_t i = 0; i < arm.limits().size(); ++i)
      limits_[static_cast<Eigen::Index>(i)] = arm.limits()[i].velocity;
    state_.position = q;
    state_.velocity = Eigen::VectorXd::Zero(q.size());
    state_.effort = Eigen::VectorXd::Zero(q.size());
    command_ = Eigen::VectorXd::Zero(q.size());
  }
  const std::vector<std::string>& joint_names() const override { return names_; }
  const Eigen::VectorXd& velocity_limits() const override { return limits_; }
  const hal::JointState& joint_state() const override { return state_; }
  hal::ReturnStatus set_velocity_command(const Eigen::VectorXd& v) override {
    if (!hal::within_velocity_limits(v, limits_)) return hal::ReturnStatus::error;
    command_ = v;
    return hal::ReturnStatus::ok;
  }

 protected:
  void on_activate() override { command_.setZero(); }
  hal::ReturnStatus on_read(hal::Time now, hal::Duration) override {
    state_.stamp = now;
    return hal::ReturnStatus::ok;
  }
  // the echo: the commanded velocity held for one period
  hal::ReturnStatus on_write(hal::Time, hal::Duration period) override {
    state_.position += command_ * period.count();
    state_.velocity = command_;
    return hal::ReturnStatus::ok;
  }

 private:
  std::vector<std::string> names_;
  Eigen::VectorXd limits_;
  Eigen::VectorXd command_;
  hal::JointState state_;
};

class FakeBase final : public hal::MobileBase {
 public:
  FakeBase() : hal::MobileBase("fake base") {}
  const hal::Odometry& odometry() const override { return odometry_; }
  hal::Twist2d twist_limits() const override { return {0.6, 0.6, 1.0}; }
  hal::ReturnStatus set_twist_command(const hal::Twist2d& twist) override {
    if (!hal::within_twist_limits(twist, twist_limits())) return hal::ReturnStatus::error;
    command_ = twist;
    return hal::ReturnStatus::ok;
  }

 protected:
  hal::ReturnStatus on_read(hal::Time now, hal::Duration) override {
    odometry_.stamp = now;
    return hal::ReturnStatus::ok;
  }
  hal::ReturnStatus on_write(hal::Time, hal::Duration period) override {
    const double c = std::cos(odometry_.pose.yaw), s = std::sin(odometry_.pose.yaw);
    odometry_.pose.x += (c * command_.vx - s * command_.vy) * period.count();
    odometry_.pose.y += (s * command_.vx + c * command_.vy) * period.count();
    odometry_.pose.yaw += command_.wz * period.count();
    odometry_.twist = command_;
    return hal::ReturnStatus::ok;
  }

 private:
  hal::Twist2d command_;
  hal::Odometry odometry_;
};

class FakeGripper final : public hal::Gripper {
 public:
  FakeGripper() : hal::Gripper("fake gripper") {}
  const hal::GripperState& gripper_state() const override { return state_; }
  hal::GripperLimits limits() const override { return {0.1, 0.1, 40.0}; }
  hal::ReturnStatus set_command(const hal::GripperCommand& command) override {
    if (!hal::within_gripper_limits(command, limits())) return hal::ReturnStatus::error;
    state_.width = command.width;
    return hal::ReturnStatus::ok;
  }

 protected:
  hal::ReturnStatus on_read(hal::Time now, hal::Duration) override {
    state_.stamp = now;
    return hal::ReturnStatus::ok;
  }
  hal::ReturnStatus on_write(hal::Time, hal::Duration) override { return hal::ReturnStatus::ok; }

 private:
  hal::GripperState state_;
};

class FakeWristSensor final : public hal::ForceTorqueSensor {
 public:
  explicit FakeWristSensor(std::shared_ptr<FakeWorld> world)
      : hal::ForceTorqueSensor("fake wrist sensor"), world_(std::move(world)) {}
  const hal::Wrench& wrench() const override { return wrench_; }
  Eigen::Vector2d range() const override { return {100.0, 12.0}; }

 protected:
  hal::ReturnStatus on_read(hal::Time now, hal::Duration) override {
    wrench_.stamp = now;
    wrench_.force = world_->force;
    return hal::ReturnStatus::ok;
  }
  hal::ReturnStatus on_write(hal::Time, hal::Duration) override { return hal::ReturnStatus::ok; }

 private:
  std::shared_ptr<FakeWorld> world_;
  hal::Wrench wrench_;
};

class FakeCamera final : public hal::StereoCamera {
 public:
  explicit FakeCamera(std::shared_ptr<FakeWorld> world)
      : hal::StereoCamera("fake camera"),
        world_(std::move(world)),
        calibration_(fake_calibration()),
        full_(hal::finer_calibration(calibration_, 2)) {}
  using hal::StereoCamera::calibration;
  const hal::StereoCalibration& calibration(hal::Readout readout) const override {
    return readout == hal::Readout::full ? full_ : calibration_;
  }
  hal::ReturnStatus set_readout(hal::Readout readout) override {
    world_->readout = readout;
    return hal::ReturnStatus::ok;
  }
  hal::Readout readout() const override { return world_->readout; }
  hal::ReturnStatus grab() override {
    ++world_->grabs;
    if (world_->camera_fails || state() != hal::LifecycleState::active) return hal::ReturnStatus::error;
    if (world_->grab_wall_time > 0.0)
      std::this_thread::sleep_for(std::chrono::duration<double>(world_->grab_wall_time));
    const int scale = world_->readout == hal::Readout::full ? 2 : 1;
    cv::resize(world_->left, left_, cv::Size(), scale, scale, cv::INTER_NEAREST);
    cv::resize(world_->right, right_, cv::Size(), scale, scale, cv::INTER_NEAREST);
    stamp_ = hal::Time(world_->time);
    return hal::ReturnStatus::ok;
  }
  hal::ReturnStatus retrieve(hal::CameraSide side, cv::Mat& image) const override {
    return hal::copy_latched(left_, right_, side, image);
  }
  hal::Time grab_stamp() const override { return stamp_; }

 protected:
  hal::ReturnStatus on_read(hal::Time, hal::Duration) override { return hal::ReturnStatus::ok; }
  hal::ReturnStatus on_write(hal::Time, hal::Duration) override { return hal::ReturnStatus::ok; }

 private:
  std::shared_ptr<FakeWorld> world_;
  hal::StereoCalibration calibration_;
  hal::StereoCalibration full_;
  cv::Mat left_, right_;
  hal::Time stamp_{0.0};
};

class FakeLaser final : public hal::LaserScanner {
 public:
  explicit FakeLaser(std::shared_ptr<FakeWorld> world) : hal::LaserScanner("fake laser"), world_(std::move(world)) {}
  bool take_scan(hal::LaserScan& scan) override {
    if (world_->time + 1e-9 < next_) return false;
    next_ = world_->time + 0.1;
    ++world_->sweeps;
    scan = {};
    scan.stamp = hal::Time(world_->time);
    scan.angle_min = -M_PI / 2.0;
    scan.angle_increment = M_PI / 4.0;
    scan.ranges.assign(5, world_->laser_range);
    return true;
  }
  hal::Pose2d mount() const override { return {0.25, 0.0, 0.0}; }

 protected:
  hal::ReturnStatus on_read(hal::Time, hal::Duration) override { return hal::ReturnStatus::ok; }
  hal::ReturnStatus on_write(hal::Time, hal::Duration) override { return hal::ReturnStatus::ok; }

 private:
  std::shared_ptr<FakeWorld> world_;
  double next_ = 0.0;
};

class FakeClock final : public hal::Clock {
 public:
  explicit FakeClock(std::shared_ptr<FakeWorld> world) : world_(std::move(world)) {}
  hal::Time now() const override { return hal::Time(world_->time); }
  hal::ReturnStatus wait_until(hal::Time time) override {
    if (time.count() > world_->time) world_->time = time.count();
    return hal::ReturnStatus::ok;
  }

 private:
  std::shared_ptr<FakeWorld> world_;
};

}  // namespace

hal::StereoCalibration fake_calibration() {
  hal::StereoCalibration c;
  for (hal::CameraIntrinsics* k : {&c.left, &c.right}) {
    k->width = 640;
    k->height = 240;
    k->K << 290.0, 0.0, 319.5, 0.0, 290.0, 119.5, 0.0, 0.0, 1.0;
  }
  c.end_effector_frame = "tcp";
  // the camera 10 cm above the tool, looking along it (optical z = tool z), the right one 90 mm to its right
  c.ee_T_left = Eigen::Translation3d(-0.045, -0.10, 0.0) * Eigen::Isometry3d::Identity();
  c.ee_T_right = Eigen::Translation3d(0.045, -0.10, 0.0) * Eigen::Isometry3d::Identity();
  return c;
}

hal::Robot make_fake_robot(std::shared_ptr<FakeWorld> world, const kinematics::ArmModel& arm,
                           const Eigen::VectorXd& q) {
  hal::Robot robot;
  robot.arm = std::make_unique<FakeArm>(arm, q);
  robot.base = std::make_unique<FakeBase>();
  robot.gripper = std::make_unique<FakeGripper>();
  robot.wrist_sensor = std::make_unique<FakeWristSensor>(world);
  robot.camera = std::make_unique<FakeCamera>(world);
  if (world->laser_range > 0.0) robot.laser = std::make_unique<FakeLaser>(world);
  robot.clock = std::make_unique<FakeClock>(world);
  return robot;
}

}  // namespace librarian::testing
