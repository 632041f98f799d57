#include "librarian/bridge/robot_server.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <map>
#include <optional>
#include <thread>

#include "librarian/bridge/conversions.h"
#include "librarian/common/error.h"
#include "librarian/hal/command_checks.h"
#include "librarian_msgs/arm_command_t.hpp"
#include "librarian_msgs/arm_status_t.hpp"
#include "librarian_msgs/base_odometry_t.hpp"
#include "librarian_msgs/base_twist_t.hpp"
#include "librarian_msgs/camera_trigger_t.hpp"
#include "librarian_msgs/emergency_stop_t.hpp"
#include "librarian_msgs/gripper_command_t.hpp"
#include "librarian_msgs/gripper_status_t.hpp"
#include "librarian_msgs/laser_scan_t.hpp"
#include "librarian_msgs/step_request_t.hpp"
#include "librarian_msgs/wrench_t.hpp"

namespace librarian::bridge {
namespace {

using WallClock = std::chrono::steady_clock;
using librarian_msgs::arm_status_t;

constexpr auto kHeartbeat = std::chrono::milliseconds(100);        // states again while no step comes
constexpr auto kLostCommandWait = std::chrono::milliseconds(500);  // for a command not yet in
constexpr auto kInfoPeriod = std::chrono::milliseconds(200);       // the calibration again, for late joiners

void check(const RobotServerOptions& o) {
  const auto require = [](bool ok, const std::string& what) {
    if (!ok) throw InputError("robot server: " + what);
  };
  require(o.pace > 0.0 && o.pace <= 10.0, "pace must be in (0, 10]");
  require(o.control_period >= 0.0005 && o.control_period <= 0.02, "control_period must be in [0.0005, 0.02] s");
  require(o.expiry_cycles >= 1 && o.expiry_cycles <= 1000, "expiry_cycles must be in [1, 1000]");
  require(o.start_tolerance > 0.0 && o.start_tolerance <= 1.0, "start_tolerance must be in (0, 1] rad");
  require(o.idle_exit >= 0.0, "idle_exit must be non-negative");
  require(o.max_joint_acceleration >= 0.0, "max_joint_acceleration must be non-negative (0: not checked)");
  require(o.force_limit > 0.0, "force_limit must be positive");
  require(o.full_readout_factor >= 1 && o.full_readout_factor <= 8, "full_readout_factor must be in [1, 8]");
  require(o.joint_limits.empty() || o.joint_limits.size() == 7, "joint_limits must name the 7 joints, or none");
  for (const kinematics::JointLimits& l : o.joint_limits)
    require(std::isfinite(l.lower) && std::isfinite(l.upper) && l.lower < l.upper,
            "a joint's limits must be lower < upper");
}

constexpr double kAtJointLimit = 1e-3;  // rad: a joint this near its limit is at it

// a command and the robot time it arrived at
template <typename Message>
struct Received {
  Message message;
  hal::Time at{0.0};
};

}  // namespace

class RobotServer::Impl {
 public:
  Impl(hal::Robot& robot, RobotServerOptions options)
      : robot_(robot),
        options_((check(options), std::move(options))),
        link_(options_.provider, options_.channel_prefix) {
    if (!robot_.arm || !robot_.base || !robot_.gripper || !robot_.wrist_sensor || !robot_.camera || !robot_.clock)
      throw InputError("robot server: the robot lacks a device");
    subscribe();
  }

  ServeReport serve(const std::atomic<bool>& stop) {
    publish_info();
    take_scan();
    publish_state();
    last_heard_ = WallClock::now();
    pace_origin_ = {WallClock::now(), robot_.clock->now()};
    while (!stop.load() && report_.failure.empty() && !idle()) {
      if (options_.stepping == Stepping::lockstep) {
        serve_lockstep();
      } else {
        serve_paced();
      }
      if (WallClock::now() - last_info_ >= kInfoPeriod) publish_info();
    }
    halt();
    report_.received = link_.totals();
    report_.robot_time = robot_.clock->now().count();
    return report_;
  }

 private:
  void subscribe() {
    link_.subscribe<librarian_msgs::arm_command_t>(
        messages::kArmCommand, [this](const librarian_msgs::arm_command_t& m) { take_arm_command(m); });
    link_.subscribe<librarian_msgs::base_twist_t>(messages::kBaseTwist, [this](const librarian_msgs::base_twist_t& m) {
      heard();
      twist_ = Received<librarian_msgs::base_twist_t>{m, robot_.clock->now()};
    });
    link_.subscribe<librarian_msgs::gripper_command_t>(messages::kGripperCommand,
                                                       [this](const librarian_msgs::gripper_command_t& m) {
                                                         heard();
                                                         gripper_command_ = m;
                                                       });
    link_.subscribe<librarian_msgs::camera_trigger_t>(
        messages::kCameraTrigger, [this](const librarian_msgs::camera_trigger_t& m) { take_trigger(m); });
    link_.subscribe<librarian_msgs::step_request_t>(messages::kStepRequest,
                                                    [this](const librarian_msgs::step_request_t& m) {
                                                      heard();
                                                      if (options_.stepping == Stepping::lockstep) pending_ = m;
                                                    });
    // a stop is never dropped for its order: each source's latest word counts
    link_.subscribe<librarian_msgs::emergency_stop_t>(
        messages::kEmergencyStop, [this](const librarian_msgs::emergency_stop_t& m) { take_stop(m); }, false);
  }

  void heard() {
    last_heard_ = WallClock::now();
    heard_once_ = true;
  }
  bool idle() const {
    return options_.idle_exit > 0.0 && heard_once_ &&
           WallClock::now() - last_heard_ > std::chrono::duration<double>(options_.idle_exit);
  }

  // the checks every arm command passes before it is taken: finite, within the limits, and
  // the first after a start or stop near the measured state
  void take_arm_command(const librarian_msgs::arm_command_t& m) {
    heard();
    last_arm_sequence_ = m.sequence;
    if (stopped()) return;  // nothing is taken while stopped
    const Eigen::Map<const Eigen::VectorXd> velocity(m.velocity, 7);
    const Eigen::Map<const Eigen::VectorXd> position(m.position, 7);
    const Eigen::VectorXd& limits = robot_.arm->velocity_limits();
    const char* why = nullptr;
    std::int32_t fault = std::int32_t{arm_status_t::FAULT_COMMAND_REFUSED};  // what the status says of a refusal
    if (!velocity.allFinite() || !position.allFinite()) {
      why = "not finite";
    } else if (!hal::within_velocity_limits(velocity, limits)) {
      why = "beyond the velocity limits";
    } else if (!within_joint_limits(position, velocity)) {
      why = "beyond the joint limits";
      fault = std::int32_t{arm_status_t::FAULT_JOINT_LIMIT};
    } else if (!guard_passed_ &&
               (position - robot_.arm->joint_state().position).cwiseAbs().maxCoeff() > options_.start_tolerance) {
      why = "the first after a start or stop, and not near the measured joints";
    } else if (options_.max_joint_acceleration > 0.0 && acceleration(velocity) > options_.max_joint_acceleration) {
      why = "accelerating beyond the limit";
    }
    if (why) {
      if (!refused_) spdlog::warn("robot server: an arm command {}: refused, the arm holds", why);
      refusal_fault_ = fault;
      ++report_.refused_commands;
      refused_ = true;
      guard_passed_ = false;
      arm_command_.reset();
      return;
    }
    report_.peak_joint_acceleration = std::max(report_.peak_joint_acceleration, acceleration(velocity));
    guard_passed_ = true;
    refused_ = false;
    last_velocity_ = velocity;
    arm_command_ = Received<librarian_msgs::arm_command_t>{m, robot_.clock->now()};
  }

  // the position reference inside every joint's limits, and no joint at a limit driven further out
  bool within_joint_limits(const Eigen::Ref<const Eigen::VectorXd>& position,
                           const Eigen::Ref<const Eigen::VectorXd>& velocity) const {
    const std::vector<kinematics::JointLimits>& limits = options_.joint_limits;
    if (limits.empty()) return true;
    const Eigen::VectorXd& measured = robot_.arm->joint_state().position;
    for (std::size_t j = 0; j < limits.size(); ++j) {
      const Eigen::Index i = static_cast<Eigen::Index>(j);
      if (position[i] < limits[j].lower - kAtJointLimit || position[i] > limits[j].upper + kAtJointLimit) return false;
      if (measured[i] >= limits[j].upper - kAtJointLimit && velocity[i] > 0.0) return false;
      if (measured[i] <= limits[j].lower + kAtJointLimit && velocity[i] < 0.0) return false;
    }
    return true;
  }

  // rad/s^2, from the last velocity taken (zero after a start or stop) over one period
  double acceleration(const Eigen::VectorXd& velocity) const {
    const Eigen::VectorXd last = guard_passed_ && last_velocity_.size() == velocity.size()
                                     ? last_velocity_
                                     : Eigen::VectorXd::Zero(velocity.size());
    return (velocity - last).cwiseAbs().maxCoeff() / options_.control_period;
  }

  void take_stop(const librarian_msgs::emergency_stop_t& m) {
    const bool was = stopped();
    if (m.stop && !stopping_[m.source]) ++report_.emergency_stops;
    stopping_[m.source] = m.stop;
    if (stopped() && !was) {
      spdlog::warn("robot server: emergency stop from '{}'", m.source);
      arm_command_.reset();
      twist_.reset();
      guard_passed_ = false;
    }
    // the arm's word on it at once, not at the next step
    if (stopped() != was) {
      arm_fault_ =
          stopped() ? std::int32_t{arm_status_t::FAULT_EMERGENCY_STOP} : std::int32_t{arm_status_t::FAULT_NONE};
      if (!stopped()) spdlog::info("robot server: emergency stop released");
      publish_state();
    }
  }
  bool stopped() const {
    for (const auto& [source, stop] : stopping_)
      if (stop) return true;
    return false;
  }

  void take_trigger(const librarian_msgs::camera_trigger_t& m) {
    heard();
    const std::optional<hal::Readout> readout = readout_of(m.readout);
    if (!readout) {
      ++report_.refused_commands;
      return;
    }
    cv::Mat left, right;
    if (robot_.camera->set_readout(*readout) != hal::ReturnStatus::ok ||
        robot_.camera->grab() != hal::ReturnStatus::ok ||
        robot_.camera->retrieve(hal::CameraSide::left, left) != hal::ReturnStatus::ok ||
        robot_.camera->retrieve(hal::CameraSide::right, right) != hal::ReturnStatus::ok) {
      spdlog::error("robot server: the cameras failed to grab");
      return;
    }
    librarian_msgs::stereo_image_t pair = to_stereo_image(left, right, robot_.camera->grab_stamp(), *readout);
    link_.publish(messages::kStereo, pair);
    ++report_.frames;
  }

  // the commands as they stand now, onto the devices
  void apply_commands() {
    const hal::Time now = robot_.clock->now();
    const hal::Duration deadline(options_.expiry_cycles * options_.control_period + 1e-9);
    arm_fault_ = arm_status_t::FAULT_NONE;
    Eigen::VectorXd velocity = Eigen::VectorXd::Zero(robot_.arm->dof());
    if (stopped()) {
      arm_fault_ = arm_status_t::FAULT_EMERGENCY_STOP;
    } else if (frozen_) {
      arm_fault_ = arm_status_t::FAULT_FORCE_LIMIT;
    } else if (refused_) {
      arm_fault_ = refusal_fault_;
    } else if (arm_command_ && now - arm_command_->at > deadline) {
      ++report_.expirations;
      spdlog::warn("robot server: no fresh arm command for {} cycles: the arm stops", options_.expiry_cycles);
      arm_command_.reset();
      guard_passed_ = false;
      expired_ = true;
      arm_fault_ = arm_status_t::FAULT_COMMAND_EXPIRED;
    } else if (arm_command_) {
      velocity = Eigen::Map<const Eigen::VectorXd>(arm_command_->message.velocity, 7);
    } else if (expired_) {
      arm_fault_ = arm_status_t::FAULT_COMMAND_EXPIRED;  // until a command passes the guard again
    }
    if (arm_command_) expired_ = false;
    robot_.arm->set_velocity_command(velocity);
    hal::Twist2d twist;
    if (twist_ && !stopped() && now - twist_->at <= deadline) {
      twist = {twist_->message.vx, twist_->message.vy, twist_->message.wz};
    }
    if (robot_.base->set_twist_command(twist) != hal::ReturnStatus::ok) robot_.base->set_twist_command({});
    if (gripper_command_ && !stopped()) {
      const hal::GripperCommand g{gripper_command_->width, gripper_command_->speed, gripper_command_->max_force};
      if (robot_.gripper->set_command(g) != hal::ReturnStatus::ok) ++report_.refused_commands;
      gripper_command_.reset();
    }
  }

  // one cycle or more of robot time, to `target`, with the commands as they stand
  void step_to(hal::Time target) {
    if (!report_.failure.empty()) return;
    apply_commands();
    std::string failed;
    const hal::Duration period(options_.control_period);
    if (robot_.write_all(robot_.clock->now(), period, &failed) != hal::ReturnStatus::ok) {
      report_.failure = "write failed on " + failed;
      return;
    }
    const hal::Time before = robot_.clock->now();
    robot_.clock->wait_until(target);
    report_.steps += std::max<std::int64_t>(1, std::llround((robot_.clock->now() - before).count() / period.count()));
    if (robot_.read_all(robot_.clock->now(), period, &failed) != hal::ReturnStatus::ok) {
      report_.failure = "read failed on " + failed;
      return;
    }
    watch_force();
    take_scan();
    publish_state();
  }

  // the laser's sweep completed by now, if one is: published before the arm's state of the
  // same instant, and kept for the heartbeat
  void take_scan() {
    if (!robot_.laser) return;
    hal::LaserScan scan;
    if (!robot_.laser->take_scan(scan)) return;
    last_scan_ = to_laser_scan(scan);
    link_.publish(messages::kLaserScan, *last_scan_);
  }

  // the force limit: a force above it freezes the arm until it is below and a command passes
  // the start guard again
  void watch_force() {
    const double force = robot_.wrist_sensor->wrench().force.norm();
    report_.peak_force = std::max(report_.peak_force, force);
    if (force > options_.force_limit && !frozen_) {
      spdlog::warn("robot server: {:.0f} N on the wrist, above the {:.0f} N limit: the arm freezes", force,
                   options_.force_limit);
      ++report_.force_freezes;
      frozen_ = true;
      arm_command_.reset();
      guard_passed_ = false;
    } else if (frozen_ && force <= options_.force_limit && arm_command_) {
      frozen_ = false;
    }
  }

  // a step asked for, once the arm command sent before it is in: a datagram lost on the way
  // is waited for kLostCommandWait, then the step goes on without it (and is counted)
  void serve_lockstep() {
    link_.handle(std::chrono::milliseconds(pending_ ? 1 : 20));
    if (pending_) {
      const bool in = pending_->arm_command_sequence == 0 || pending_->arm_command_sequence == last_arm_sequence_;
      if (!in && !waiting_since_) waiting_since_ = WallClock::now();
      if (in || WallClock::now() - *waiting_since_ >= kLostCommandWait) {
        if (!in) {
          ++report_.lost_commands;
          spdlog::warn("robot server: arm command {} lost on the way: the step goes on with the one before",
                       pending_->arm_command_sequence);
        }
        const hal::Time target = from_utime(pending_->target_utime);
        pending_.reset();
        waiting_since_.reset();
        step_to(target);
      }
    }
    if (WallClock::now() - last_state_ >= kHeartbeat) {
      // the last sweep again, for a client that joined after it (its stamp says it is old)
      if (last_scan_) link_.publish(messages::kLaserScan, *last_scan_);
      publish_state();
    }
  }

  // one cycle, then the rest of its wall time listening; a twin behind the wall clock by more
  // than a cycle (a render, a slow step) does not race to catch up, which would let its
  // client's commands expire: its robot time stands still for the time it lost
  void serve_paced() {
    link_.handle(std::chrono::milliseconds(0));
    step_to(robot_.clock->now() + hal::Duration(options_.control_period));
    const std::chrono::duration<double> cycle(options_.control_period / options_.pace);
    auto due = wall_due();
    const auto behind = WallClock::now() - due;
    if (behind > cycle) {
      ++report_.slips;
      report_.slipped_time += std::chrono::duration<double>(behind).count();
      pace_origin_.wall += std::chrono::duration_cast<WallClock::duration>(behind);
      due = wall_due();
    }
    // the rest of the cycle listens, so commands are taken as they come
    while (WallClock::now() < due) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(due - WallClock::now());
      if (left.count() <= 0) {
        std::this_thread::sleep_until(due);
        break;
      }
      link_.handle(left);
    }
  }
  // when the wall clock reaches the robot's time, at the pace
  WallClock::time_point wall_due() const {
    const double robot_seconds = (robot_.clock->now() - pace_origin_.robot).count();
    return pace_origin_.wall + std::chrono::duration_cast<WallClock::duration>(
                                   std::chrono::duration<double>(robot_seconds / options_.pace));
  }

  // every state of this instant; the arm's last, so that a client that has its stamp has the
  // rest (one socket delivers in order): in lockstep it reads them all of the same step
  void publish_state() {
    last_state_ = WallClock::now();
    publish_wrench();
    publish_gripper();
    publish_odometry();
    const hal::JointState& joints = robot_.arm->joint_state();
    arm_status_t arm{};
    arm.utime = to_utime(robot_.clock->now());
    for (int j = 0; j < 7 && j < joints.position.size(); ++j) {
      arm.position[j] = joints.position[j];
      arm.velocity[j] = joints.velocity[j];
      arm.effort[j] = joints.effort.size() > j ? joints.effort[j] : 0.0;
    }
    arm.fault = arm_fault_;
    link_.publish(messages::kArmStatus, arm);
  }

  void publish_wrench() {
    const hal::Wrench& w = robot_.wrist_sensor->wrench();
    librarian_msgs::wrench_t wrench{};
    wrench.utime = to_utime(w.stamp);
    for (int i = 0; i < 3; ++i) {
      wrench.force[i] = w.force[i];
      wrench.torque[i] = w.torque[i];
    }
    link_.publish(messages::kWrench, wrench);
  }

  void publish_gripper() {
    const hal::GripperState& g = robot_.gripper->gripper_state();
    librarian_msgs::gripper_status_t gripper{};
    gripper.utime = to_utime(g.stamp);
    gripper.width = g.width;
    gripper.speed = g.speed;
    gripper.force = g.force;
    link_.publish(messages::kGripperStatus, gripper);
  }

  void publish_odometry() {
    const hal::Odometry& o = robot_.base->odometry();
    librarian_msgs::base_odometry_t odometry{};
    odometry.utime = to_utime(o.stamp);
    odometry.x = o.pose.x;
    odometry.y = o.pose.y;
    odometry.yaw = o.pose.yaw;
    odometry.vx = o.twist.vx;
    odometry.vy = o.twist.vy;
    odometry.wz = o.twist.wz;
    link_.publish(messages::kBaseOdometry, odometry);
  }

  void publish_info() {
    last_info_ = WallClock::now();
    librarian_msgs::camera_info_t info =
        to_camera_info(robot_.camera->calibration(hal::Readout::decimated), options_.full_readout_factor);
    info.utime = to_utime(robot_.clock->now());
    link_.publish(messages::kCameraInfo, info);
  }

  // everything still, before serving ends
  void halt() {
    robot_.arm->set_velocity_command(Eigen::VectorXd::Zero(robot_.arm->dof()));
    robot_.base->set_twist_command({});
    robot_.write_all(robot_.clock->now(), hal::Duration(options_.control_period));
  }

  hal::Robot& robot_;
  RobotServerOptions options_;
  LcmLink link_;
  ServeReport report_;
  std::optional<Received<librarian_msgs::arm_command_t>> arm_command_;
  std::optional<Received<librarian_msgs::base_twist_t>> twist_;
  std::optional<librarian_msgs::gripper_command_t> gripper_command_;
  std::optional<librarian_msgs::laser_scan_t> last_scan_;
  std::map<std::string, bool> stopping_;                   // by source: its latest word
  std::optional<librarian_msgs::step_request_t> pending_;  // lockstep: the step asked for
  std::optional<WallClock::time_point> waiting_since_;     // for its arm command
  std::int64_t last_arm_sequence_ = 0;                     // of the last arm command that came
  bool guard_passed_ = false;
  bool frozen_ = false;
  Eigen::VectorXd last_velocity_;
  bool refused_ = false;
  std::int32_t refusal_fault_ = std::int32_t{arm_status_t::FAULT_COMMAND_REFUSED};  // the last refusal's code
  bool expired_ = false;
  std::int32_t arm_fault_ = arm_status_t::FAULT_NONE;
  bool heard_once_ = false;
  WallClock::time_point last_heard_;
  WallClock::time_point last_state_;
  WallClock::time_point last_info_;
  struct PaceOrigin {
    WallClock::time_point wall;
    hal::Time robot{0.0};
  } pace_origin_;  // paced: the wall and robot times that the pace counts from
};

RobotServer::RobotServer(hal::Robot& robot, RobotServerOptions options)
    : impl_(std::make_unique<Impl>(robot, std::move(options))) {}
RobotServer::~RobotServer() = default;

ServeReport RobotServer::serve(const std::atomic<bool>& stop) { return impl_->serve(stop); }

}  // namespace librarian::bridge
