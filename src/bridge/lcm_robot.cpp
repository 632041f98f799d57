#include "librarian/bridge/lcm_robot.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <poll.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <limits>
#include <mutex>
#include <optional>
#include <thread>

#include "librarian/bridge/conversions.h"
#include "librarian/common/error.h"
#include "librarian/common/yaml_fields.h"
#include "librarian/hal/calibration_io.h"
#include "librarian/hal/command_checks.h"
#include "librarian/kinematics/librarian_arm.h"
#include "librarian_msgs/arm_command_t.hpp"
#include "librarian_msgs/arm_status_t.hpp"
#include "librarian_msgs/base_odometry_t.hpp"
#include "librarian_msgs/base_twist_t.hpp"
#include "librarian_msgs/camera_trigger_t.hpp"
#include "librarian_msgs/gripper_command_t.hpp"
#include "librarian_msgs/gripper_status_t.hpp"
#include "librarian_msgs/laser_scan_t.hpp"
#include "librarian_msgs/step_request_t.hpp"
#include "librarian_msgs/wrench_t.hpp"

namespace librarian::bridge {
namespace {

using Clock = std::chrono::steady_clock;
using librarian_msgs::arm_status_t;

std::chrono::milliseconds to_ms(double seconds) {
  return std::chrono::milliseconds(static_cast<std::int64_t>(std::ceil(seconds * 1000.0)));
}

const char* fault_name(std::int32_t fault) {
  switch (fault) {
    case arm_status_t::FAULT_JOINT_LIMIT:
      return "a joint at its limit";
    case arm_status_t::FAULT_SERVO:
      return "a servo fault";
    case arm_status_t::FAULT_COMMAND_EXPIRED:
      return "no fresh command within the deadline";
    case arm_status_t::FAULT_EMERGENCY_STOP:
      return "the emergency stop";
    case arm_status_t::FAULT_COMMAND_REFUSED:
      return "a command refused (non-finite, beyond the limits, or far from the measured state)";
    default:
      return "an unknown fault";
  }
}

// the client's end of the link. A receiving thread keeps the latest of every state (reads see
// the robot's newest word, however long the client thought) and streams the arm's and the
// base's last commands on while the client is late with the next, for up to command_hold:
// as a servo thread would. Everything the devices touch is under the session's lock.
class ClientSession final : public LcmRobotLink {
 public:
  explicit ClientSession(LcmRobotOptions options)
      : options_(std::move(options)), link_(options_.provider, options_.channel_prefix) {
    subscribe();
    socket_ = link_.file_descriptor();
    receiver_ = std::thread([this] { receive(); });
  }
  ~ClientSession() override {
    stopping_.store(true);
    receiver_.join();
  }
  ClientSession(const ClientSession&) = delete;
  ClientSession& operator=(const ClientSession&) = delete;

  ChannelCounts totals() const override {
    const std::lock_guard<std::mutex> held(mutex_);
    return link_.totals();
  }
  bool lost() const override { return lost_.load(); }
  const LcmRobotOptions& options() const { return options_; }

  // the session's lock: every read of a state, every publish, every wait holds it
  std::unique_lock<std::mutex> lock() const { return std::unique_lock<std::mutex>(mutex_); }

  // the robot's time: the last arm status's stamp
  hal::Time now() const { return arm ? from_utime(arm->utime) : hal::Time(0.0); }

  // waits, the lock held, until `ready` holds, at most `seconds` of wall time; false when it
  // did not
  template <typename Ready>
  bool wait(std::unique_lock<std::mutex>& held, double seconds, Ready ready) {
    return changed_.wait_until(held, Clock::now() + to_ms(seconds), ready);
  }

  // the first message of a device, or a setup error that says where it was looked for
  template <typename Ready>
  void wait_first(const std::string& device, const messages::Channel& channel, Ready ready) {
    std::unique_lock<std::mutex> held = lock();
    if (wait(held, options_.connect_timeout, ready)) return;
    throw hal::SetupError(
        fmt::format("{}: nothing on {} within {} s on {}: is the robot's bridge or `librarian twin` running there?",
                    device, link_.channel_name(channel), options_.connect_timeout, link_.provider()));
  }

  // asks a lockstep twin to step to `target` and waits for the arm's state there; a link
  // that stays quiet is lost
  bool advance_to(hal::Time target) {
    std::unique_lock<std::mutex> held = lock();
    if (lost_) return false;
    librarian_msgs::step_request_t step{};
    step.utime = to_utime(now());
    step.target_utime = to_utime(target);
    step.arm_command_sequence = last_arm_command;
    link_.publish(messages::kStepRequest, step);
    step_target_ = std::max(step_target_, step.target_utime);
    const hal::Time arrived = target - hal::Duration(0.5 * options_.control_period);
    if (wait(held, options_.link_timeout, [&] { return now() >= arrived; })) return true;
    lose(messages::kArmStatus);
    return false;
  }

  // triggers the cameras and waits, the lock held, for the pair they latch
  bool grab(std::unique_lock<std::mutex>& held, hal::Readout readout) {
    if (lost_) return false;
    const std::int64_t last = pair ? pair->sequence : -1;
    librarian_msgs::camera_trigger_t trigger{};
    trigger.utime = to_utime(now());
    trigger.readout = readout_code(readout);
    link_.publish(messages::kCameraTrigger, trigger);
    const std::int64_t asked = trigger.utime;
    if (wait(held, options_.link_timeout, [&] {
          return pair && pair->sequence != last && pair->utime >= asked && pair->readout == trigger.readout;
        }))
      return true;
    lose(messages::kStereo);
    return false;
  }

  // the client's own commands, the lock held: sent, and kept to be streamed on
  bool send_arm(librarian_msgs::arm_command_t& m) {
    if (!link_.publish(messages::kArmCommand, m)) return false;
    last_arm_command = m.sequence;
    arm_sent_ = Sent<librarian_msgs::arm_command_t>{m, m.utime, m.utime};
    return true;
  }
  bool send_base(librarian_msgs::base_twist_t& m) {
    if (!link_.publish(messages::kBaseTwist, m)) return false;
    base_sent_ = Sent<librarian_msgs::base_twist_t>{m, m.utime, m.utime};
    return true;
  }

  // any other message, the lock held
  template <typename Message>
  bool publish(const messages::Channel& channel, Message& m) {
    return link_.publish(channel, m);
  }

  std::int64_t last_arm_command = 0;  // the sequence of the client's last arm command
  // whether the arm's expiry, as it stands, is no fault of the client's: decided when the
  // arm first reports it, by whether the client's last command then was to hold still (or
  // there was none)
  bool expiry_excused = false;
  // an expiry in a motion that the client has not been told of: it may have commanded again
  // (and cleared the fault) before it read a state that showed it
  bool unreported_expiry = false;
  std::optional<arm_status_t> arm;
  std::optional<librarian_msgs::wrench_t> wrench;
  std::optional<librarian_msgs::gripper_status_t> gripper;
  std::optional<librarian_msgs::base_odometry_t> odometry;
  std::optional<librarian_msgs::camera_info_t> info;
  std::optional<librarian_msgs::stereo_image_t> pair;
  std::optional<librarian_msgs::laser_scan_t> scan;

 private:
  template <typename Message>
  struct Sent {
    Message message;
    std::int64_t sent_utime;      // the robot's time when the client sent it
    std::int64_t streamed_utime;  // the robot's time it was last sent at, by the client or the stream
    bool streams = true;          // false after a fault: only the client's next command streams again
  };

  void subscribe() {
    link_.subscribe<arm_status_t>(messages::kArmStatus, [this](const arm_status_t& m) { take_arm_state(m); });
    link_.subscribe<librarian_msgs::wrench_t>(messages::kWrench,
                                              [this](const librarian_msgs::wrench_t& m) { wrench = m; });
    link_.subscribe<librarian_msgs::gripper_status_t>(
        messages::kGripperStatus, [this](const librarian_msgs::gripper_status_t& m) { gripper = m; });
    link_.subscribe<librarian_msgs::base_odometry_t>(
        messages::kBaseOdometry, [this](const librarian_msgs::base_odometry_t& m) { odometry = m; });
    link_.subscribe<librarian_msgs::camera_info_t>(messages::kCameraInfo,
                                                   [this](const librarian_msgs::camera_info_t& m) { info = m; });
    link_.subscribe<librarian_msgs::stereo_image_t>(messages::kStereo,
                                                    [this](const librarian_msgs::stereo_image_t& m) { pair = m; });
    if (options_.laser) {
      link_.subscribe<librarian_msgs::laser_scan_t>(messages::kLaserScan,
                                                    [this](const librarian_msgs::laser_scan_t& m) { scan = m; });
    }
  }

  void take_arm_state(const arm_status_t& m) {
    const bool expired = m.fault == arm_status_t::FAULT_COMMAND_EXPIRED;
    if (expired && (!arm || arm->fault != arm_status_t::FAULT_COMMAND_EXPIRED)) {
      expiry_excused =
          !arm_sent_ || std::all_of(std::begin(arm_sent_->message.velocity), std::end(arm_sent_->message.velocity),
                                    [](double v) { return v == 0.0; });
      if (!expiry_excused) unreported_expiry = true;
    }
    // a robot whose time went back has restarted: the steps asked of it before are void
    if (arm && m.utime < arm->utime) step_target_ = std::numeric_limits<std::int64_t>::min();
    // after any fault only the client's own next command moves the arm or the base again;
    // the last one stays known, for the excuse of an expiry to come
    if (m.fault != arm_status_t::FAULT_NONE) {
      if (arm_sent_) arm_sent_->streams = false;
      if (base_sent_) base_sent_->streams = false;
    }
    arm = m;
  }

  // the receiving thread: waits for datagrams without the lock, handles them with it; a
  // socket or link that fails is reported once and retried at the poll's pace
  void receive() {
    bool failing = false;
    while (!stopping_.load()) {
      pollfd ready{socket_, POLLIN, 0};
      const int polled = ::poll(&ready, 1, 10);
      if (polled <= 0 || (ready.revents & POLLIN) == 0) {
        if (polled > 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));  // POLLERR, POLLNVAL
        continue;
      }
      bool handled = false;
      {
        const std::lock_guard<std::mutex> held(mutex_);
        handled = link_.handle(std::chrono::milliseconds(0));
        if (handled) stream_commands();
      }
      if (!handled && !failing) spdlog::error("lcm: the link failed to handle a datagram");
      failing = !handled;
      if (!handled) std::this_thread::sleep_for(std::chrono::milliseconds(10));
      changed_.notify_all();
    }
  }

  // the last commands again, at the newest state, while the client is a cycle late or more
  // and for at most command_hold since it sent them; never for states a step request asked
  // for (a lockstep robot waits for the client's own)
  void stream_commands() {
    if (!arm || arm->fault != arm_status_t::FAULT_NONE || arm->utime <= step_target_) return;
    const auto cycle = static_cast<std::int64_t>(std::llround(options_.control_period * 1e6));
    const auto hold = static_cast<std::int64_t>(std::llround(options_.command_hold * 1e6));
    const auto due = [&](auto& sent) {
      const std::int64_t late = arm->utime - sent->sent_utime;
      return sent->streams && late >= 2 * cycle && late <= hold && arm->utime > sent->streamed_utime;
    };
    if (arm_sent_ && due(arm_sent_)) {
      librarian_msgs::arm_command_t m = arm_sent_->message;
      m.utime = arm->utime;
      for (int j = 0; j < 7; ++j) m.position[j] = arm->position[j] + m.velocity[j] * options_.control_period;
      if (link_.publish(messages::kArmCommand, m)) arm_sent_->streamed_utime = arm->utime;
    }
    if (base_sent_ && due(base_sent_)) {
      librarian_msgs::base_twist_t m = base_sent_->message;
      m.utime = arm->utime;
      if (link_.publish(messages::kBaseTwist, m)) base_sent_->streamed_utime = arm->utime;
    }
  }

  void lose(const messages::Channel& channel) {
    lost_.store(true);
    spdlog::error("lcm: nothing on {} for {} s on {}: the link to the robot is lost", link_.channel_name(channel),
                  options_.link_timeout, link_.provider());
  }

  LcmRobotOptions options_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;  // notified after each datagram handled
  LcmLink link_;
  std::optional<Sent<librarian_msgs::arm_command_t>> arm_sent_;
  std::optional<Sent<librarian_msgs::base_twist_t>> base_sent_;
  std::int64_t step_target_ = std::numeric_limits<std::int64_t>::min();  // the latest step asked for
  int socket_ = -1;                                                      // what the receiving thread polls
  std::atomic<bool> lost_{false};
  std::atomic<bool> stopping_{false};
  std::thread receiver_;
};

class LcmArm final : public hal::Arm {
 public:
  explicit LcmArm(std::shared_ptr<ClientSession> session)
      : hal::Arm("lcm arm"), session_(std::move(session)), model_(kinematics::librarian_arm_model()) {
    velocity_limits_.resize(static_cast<Eigen::Index>(model_.limits().size()));
    for (std::size_t i = 0; i < model_.limits().size(); ++i)
      velocity_limits_[static_cast<Eigen::Index>(i)] = model_.limits()[i].velocity;
    command_ = Eigen::VectorXd::Zero(velocity_limits_.size());
  }

  const std::vector<std::string>& joint_names() const override { return model_.joint_names(); }
  const Eigen::VectorXd& velocity_limits() const override { return velocity_limits_; }
  const hal::JointState& joint_state() const override { return state_; }
  hal::ReturnStatus set_velocity_command(const Eigen::VectorXd& velocity) override {
    if (!hal::within_velocity_limits(velocity, velocity_limits_)) return hal::ReturnStatus::error;
    command_ = velocity;
    return hal::ReturnStatus::ok;
  }

 protected:
  void on_configure() override {
    session_->wait_first(name(), messages::kArmStatus, [&] { return session_->arm.has_value(); });
    const auto held = session_->lock();
    copy_state();
  }
  void on_activate() override { command_.setZero(); }
  void on_deactivate() override {
    command_.setZero();
    const auto held = session_->lock();
    if (session_->arm) send();
  }
  hal::ReturnStatus on_read(hal::Time, hal::Duration) override {
    const auto held = session_->lock();
    if (session_->lost() || !session_->arm) return hal::ReturnStatus::error;
    copy_state();
    if (session_->unreported_expiry) {
      session_->unreported_expiry = false;
      spdlog::error("lcm arm: the arm stopped in a motion: {}", fault_name(arm_status_t::FAULT_COMMAND_EXPIRED));
      reported_fault_ = arm_status_t::FAULT_COMMAND_EXPIRED;
      return hal::ReturnStatus::error;
    }
    if (session_->arm->fault != arm_status_t::FAULT_NONE && !expiry_excused(*session_->arm)) {
      if (session_->arm->fault != reported_fault_)
        spdlog::error("lcm arm: the arm reports {}", fault_name(session_->arm->fault));
      reported_fault_ = session_->arm->fault;
      return hal::ReturnStatus::error;
    }
    return hal::ReturnStatus::ok;
  }
  hal::ReturnStatus on_write(hal::Time, hal::Duration) override {
    const auto held = session_->lock();
    return session_->lost() || !send() ? hal::ReturnStatus::error : hal::ReturnStatus::ok;
  }

 private:
  void copy_state() {
    const arm_status_t& m = *session_->arm;
    state_.stamp = from_utime(m.utime);
    state_.position = Eigen::Map<const Eigen::VectorXd>(m.position, 7);
    state_.velocity = Eigen::Map<const Eigen::VectorXd>(m.velocity, 7);
    state_.effort = Eigen::Map<const Eigen::VectorXd>(m.effort, 7);
  }
  // an expiry that is not the client's fault: the arm was told to hold still (no command
  // need stream then: the client may think as long as it likes), or had not been commanded
  bool expiry_excused(const arm_status_t& m) const {
    return m.fault == arm_status_t::FAULT_COMMAND_EXPIRED && session_->expiry_excused;
  }
  // the velocity, and where it takes the joints by the next cycle; the session's lock held
  bool send() {
    librarian_msgs::arm_command_t m{};
    m.utime = to_utime(session_->now());
    for (int j = 0; j < 7; ++j) {
      m.velocity[j] = command_[j];
      m.position[j] = session_->arm->position[j] + command_[j] * session_->options().control_period;
    }
    return session_->send_arm(m);
  }

  std::shared_ptr<ClientSession> session_;
  kinematics::ArmModel model_;
  Eigen::VectorXd velocity_limits_;
  Eigen::VectorXd command_;
  hal::JointState state_;
  std::int32_t reported_fault_ = arm_status_t::FAULT_NONE;
};

class LcmBase final : public hal::MobileBase {
 public:
  explicit LcmBase(std::shared_ptr<ClientSession> session)
      : hal::MobileBase("lcm base"), session_(std::move(session)) {}

  const hal::Odometry& odometry() const override { return odometry_; }
  hal::Twist2d twist_limits() const override { return {0.6, 0.6, 1.0}; }
  hal::ReturnStatus set_twist_command(const hal::Twist2d& twist) override {
    if (!hal::within_twist_limits(twist, twist_limits())) return hal::ReturnStatus::error;
    command_ = twist;
    return hal::ReturnStatus::ok;
  }

 protected:
  void on_configure() override {
    session_->wait_first(name(), messages::kBaseOdometry, [&] { return session_->odometry.has_value(); });
    const auto held = session_->lock();
    copy();
  }
  void on_activate() override { command_ = {}; }
  void on_deactivate() override {
    command_ = {};
    const auto held = session_->lock();
    send();
  }
  hal::ReturnStatus on_read(hal::Time, hal::Duration) override {
    const auto held = session_->lock();
    if (session_->lost() || !session_->odometry || session_->odometry->fault != 0) return hal::ReturnStatus::error;
    copy();
    return hal::ReturnStatus::ok;
  }
  hal::ReturnStatus on_write(hal::Time, hal::Duration) override {
    const auto held = session_->lock();
    return session_->lost() || !send() ? hal::ReturnStatus::error : hal::ReturnStatus::ok;
  }

 private:
  void copy() {
    const librarian_msgs::base_odometry_t& m = *session_->odometry;
    odometry_ = {from_utime(m.utime), {m.x, m.y, m.yaw}, {m.vx, m.vy, m.wz}};
  }
  // the session's lock held
  bool send() {
    librarian_msgs::base_twist_t m{};
    m.utime = to_utime(session_->now());
    m.vx = command_.vx;
    m.vy = command_.vy;
    m.wz = command_.wz;
    return session_->send_base(m);
  }

  std::shared_ptr<ClientSession> session_;
  hal::Twist2d command_;
  hal::Odometry odometry_;
};

class LcmGripper final : public hal::Gripper {
 public:
  explicit LcmGripper(std::shared_ptr<ClientSession> session)
      : hal::Gripper("lcm gripper"), session_(std::move(session)) {}

  const hal::GripperState& gripper_state() const override { return state_; }
  hal::GripperLimits limits() const override { return {0.1, 0.1, session_->options().gripper_max_force}; }
  hal::ReturnStatus set_command(const hal::GripperCommand& command) override {
    if (!hal::within_gripper_limits(command, limits())) return hal::ReturnStatus::error;
    command_ = command;
    has_command_ = true;
    return hal::ReturnStatus::ok;
  }

 protected:
  void on_configure() override {
    session_->wait_first(name(), messages::kGripperStatus, [&] { return session_->gripper.has_value(); });
    const auto held = session_->lock();
    copy();
  }
  void on_activate() override { has_command_ = false; }
  void on_deactivate() override { has_command_ = false; }
  hal::ReturnStatus on_read(hal::Time, hal::Duration) override {
    const auto held = session_->lock();
    if (session_->lost() || !session_->gripper || session_->gripper->fault != 0) return hal::ReturnStatus::error;
    copy();
    return hal::ReturnStatus::ok;
  }
  hal::ReturnStatus on_write(hal::Time, hal::Duration) override {
    if (session_->lost()) return hal::ReturnStatus::error;
    if (!has_command_) return hal::ReturnStatus::ok;
    const auto held = session_->lock();
    librarian_msgs::gripper_command_t m{};
    m.utime = to_utime(session_->now());
    m.width = command_.width;
    m.speed = command_.speed;
    m.max_force = command_.force;
    return session_->publish(messages::kGripperCommand, m) ? hal::ReturnStatus::ok : hal::ReturnStatus::error;
  }

 private:
  void copy() {
    const librarian_msgs::gripper_status_t& m = *session_->gripper;
    state_ = {from_utime(m.utime), m.width, m.speed, m.force};
  }

  std::shared_ptr<ClientSession> session_;
  hal::GripperCommand command_;
  bool has_command_ = false;
  hal::GripperState state_;
};

class LcmWristSensor final : public hal::ForceTorqueSensor {
 public:
  explicit LcmWristSensor(std::shared_ptr<ClientSession> session)
      : hal::ForceTorqueSensor("lcm wrist sensor"), session_(std::move(session)) {}

  const hal::Wrench& wrench() const override { return wrench_; }
  Eigen::Vector2d range() const override { return {session_->options().force_range, session_->options().torque_range}; }

 protected:
  void on_configure() override {
    session_->wait_first(name(), messages::kWrench, [&] { return session_->wrench.has_value(); });
    const auto held = session_->lock();
    copy();
  }
  hal::ReturnStatus on_read(hal::Time, hal::Duration) override {
    const auto held = session_->lock();
    if (session_->lost() || !session_->wrench || session_->wrench->status != 0) return hal::ReturnStatus::error;
    copy();
    return hal::ReturnStatus::ok;
  }
  hal::ReturnStatus on_write(hal::Time, hal::Duration) override { return hal::ReturnStatus::ok; }

 private:
  void copy() {
    const librarian_msgs::wrench_t& m = *session_->wrench;
    wrench_ = {from_utime(m.utime), Eigen::Vector3d(m.force[0], m.force[1], m.force[2]),
               Eigen::Vector3d(m.torque[0], m.torque[1], m.torque[2])};
  }

  std::shared_ptr<ClientSession> session_;
  hal::Wrench wrench_;
};

class LcmStereoCamera final : public hal::StereoCamera {
 public:
  explicit LcmStereoCamera(std::shared_ptr<ClientSession> session)
      : hal::StereoCamera("lcm stereo camera"), session_(std::move(session)) {}

  using hal::StereoCamera::calibration;
  const hal::StereoCalibration& calibration(hal::Readout readout) const override {
    return readout == hal::Readout::full ? full_ : decimated_;
  }
  hal::ReturnStatus set_readout(hal::Readout readout) override {
    if (state() == hal::LifecycleState::unconfigured) return hal::ReturnStatus::error;
    readout_ = readout;
    return hal::ReturnStatus::ok;
  }
  hal::Readout readout() const override { return readout_; }
  hal::ReturnStatus grab() override {
    if (state() != hal::LifecycleState::active) return hal::ReturnStatus::error;
    std::unique_lock<std::mutex> held = session_->lock();
    if (!session_->grab(held, readout_)) return hal::ReturnStatus::error;
    const hal::StereoCalibration& expected = calibration(readout_);
    if (!from_stereo_image(*session_->pair, left_, right_) || left_.cols != expected.left.width ||
        left_.rows != expected.left.height) {
      spdlog::error("lcm stereo camera: a pair of {}x{} px where the calibration says {}x{}", session_->pair->width,
                    session_->pair->height, expected.left.width, expected.left.height);
      return hal::ReturnStatus::error;
    }
    stamp_ = from_utime(session_->pair->utime);
    return hal::ReturnStatus::ok;
  }
  hal::ReturnStatus retrieve(hal::CameraSide side, cv::Mat& image) const override {
    return hal::copy_latched(left_, right_, side, image);
  }
  hal::Time grab_stamp() const override { return stamp_; }

 protected:
  void on_configure() override {
    const std::string& file = session_->options().calibration;
    if (!file.empty()) {
      decimated_ = hal::load_calibration_file(file);
      full_factor_ = 2;
    } else {
      session_->wait_first(name(), messages::kCameraInfo, [&] { return session_->info.has_value(); });
      const auto held = session_->lock();
      std::string why;
      const std::optional<hal::StereoCalibration> c = from_camera_info(*session_->info, &why);
      if (!c) throw hal::SetupError(name() + ": the calibration on LIBRARIAN_CAMERA_INFO is no calibration: " + why);
      decimated_ = *c;
      full_factor_ = session_->info->full_readout_factor;
    }
    full_ = hal::finer_calibration(decimated_, full_factor_);
    readout_ = hal::Readout::decimated;
  }
  hal::ReturnStatus on_read(hal::Time, hal::Duration) override { return hal::ReturnStatus::ok; }
  hal::ReturnStatus on_write(hal::Time, hal::Duration) override { return hal::ReturnStatus::ok; }

 private:
  std::shared_ptr<ClientSession> session_;
  hal::StereoCalibration decimated_;
  hal::StereoCalibration full_;
  int full_factor_ = 2;
  hal::Readout readout_ = hal::Readout::decimated;
  cv::Mat left_;
  cv::Mat right_;
  hal::Time stamp_{0.0};
};

// the base's laser: the sweeps the robot publishes, each taken once; a sweep that is no
// sweep (hal::LaserScan's contract) is dropped with an error
class LcmLaserScanner final : public hal::LaserScanner {
 public:
  explicit LcmLaserScanner(std::shared_ptr<ClientSession> session)
      : hal::LaserScanner("lcm laser"), session_(std::move(session)) {}

  bool take_scan(hal::LaserScan& scan) override {
    const auto held = session_->lock();
    if (!session_->scan || session_->scan->utime <= taken_utime_) return false;
    taken_utime_ = session_->scan->utime;
    std::string why;
    std::optional<hal::LaserScan> taken = from_laser_scan(*session_->scan, &why);
    if (!taken) {
      spdlog::error("lcm laser: a sweep on LIBRARIAN_LASER_SCAN dropped: {}", why);
      return false;
    }
    scan = std::move(*taken);
    return true;
  }
  hal::Pose2d mount() const override { return session_->options().laser_mount; }

 protected:
  void on_configure() override {
    session_->wait_first(name(), messages::kLaserScan, [&] { return session_->scan.has_value(); });
  }
  hal::ReturnStatus on_read(hal::Time, hal::Duration) override {
    return session_->lost() ? hal::ReturnStatus::error : hal::ReturnStatus::ok;
  }
  hal::ReturnStatus on_write(hal::Time, hal::Duration) override { return hal::ReturnStatus::ok; }

 private:
  std::shared_ptr<ClientSession> session_;
  std::int64_t taken_utime_ = std::numeric_limits<std::int64_t>::min();
};

class LcmClock final : public hal::Clock {
 public:
  explicit LcmClock(std::shared_ptr<ClientSession> session) : session_(std::move(session)) {}
  hal::Time now() const override {
    const auto held = session_->lock();
    return session_->now();
  }
  hal::ReturnStatus wait_until(hal::Time time) override {
    if (time - now() <= hal::Duration(0.5 * session_->options().control_period))
      return session_->lost() ? hal::ReturnStatus::error : hal::ReturnStatus::ok;
    return session_->advance_to(time) ? hal::ReturnStatus::ok : hal::ReturnStatus::error;
  }

 private:
  std::shared_ptr<ClientSession> session_;
};

void check_options(const LcmRobotOptions& o) {
  const auto require = [](bool ok, const std::string& what) {
    if (!ok) throw InputError("lcm backend: " + what);
  };
  require(!o.provider.empty(), "provider must name an LCM URL");
  require(o.connect_timeout > 0.0 && o.connect_timeout <= 600.0, "connect_timeout must be in (0, 600] s");
  require(o.link_timeout > 0.0 && o.link_timeout <= 60.0, "link_timeout must be in (0, 60] s");
  require(o.control_period >= 0.0005 && o.control_period <= 0.02, "control_period must be in [0.0005, 0.02] s");
  require(o.command_hold >= 0.0 && o.command_hold <= 1.0, "command_hold must be in [0, 1] s");
  require(o.force_range > 0.0 && o.torque_range > 0.0, "force_range and torque_range must be positive");
  require(o.gripper_max_force > 0.0, "gripper_max_force must be positive");
  const hal::Pose2d& m = o.laser_mount;
  require(std::isfinite(m.x) && std::isfinite(m.y) && std::isfinite(m.yaw) && std::abs(m.x) <= 2.0 &&
              std::abs(m.y) <= 2.0 && std::abs(m.yaw) <= M_PI + 1e-9,
          "laser_mount must be within 2 m of the base's centre, its yaw in [-180, 180] degrees");
}

}  // namespace

hal::Robot make_lcm_robot(const LcmRobotOptions& options) {
  check_options(options);
  auto session = std::make_shared<ClientSession>(options);
  hal::Robot robot;
  robot.arm = std::make_unique<LcmArm>(session);
  robot.base = std::make_unique<LcmBase>(session);
  robot.gripper = std::make_unique<LcmGripper>(session);
  if (options.rdt_wrist_sensor) {
    robot.wrist_sensor = std::make_unique<drivers::RdtForceTorqueSensor>("rdt wrist sensor", *options.rdt_wrist_sensor);
  } else {
    robot.wrist_sensor = std::make_unique<LcmWristSensor>(session);
  }
  if (options.video_capture_camera) {
    robot.camera = std::make_unique<drivers::VideoCaptureStereoCamera>(
        "video capture stereo camera", *options.video_capture_camera, std::make_shared<LcmClock>(session));
  } else {
    robot.camera = std::make_unique<LcmStereoCamera>(session);
  }
  if (options.laser) robot.laser = std::make_unique<LcmLaserScanner>(session);
  robot.clock = std::make_unique<LcmClock>(session);
  robot.backend_state = session;
  return robot;
}

std::shared_ptr<LcmRobotLink> find_lcm_link(const hal::Robot& robot) {
  return std::dynamic_pointer_cast<LcmRobotLink>(robot.backend_state);
}

// a device's `driver`: lcm (nullopt) or the one named `direct`, whose keys `read` takes
template <typename Config, typename Read>
std::optional<Config> device_driver(const YamlFields& f, const std::string& key, const char* direct, Read read) {
  if (!f.has(key)) return std::nullopt;
  const YamlFields device = f.mapping(key);
  const std::string driver = device.text("driver", "lcm");
  if (driver == "lcm") {
    device.allow_only({"driver"});
    return std::nullopt;
  }
  if (driver != direct) device.fail("driver", "must be lcm or " + std::string(direct));
  return read(device);
}

drivers::RdtSensorConfig rdt_config(const YamlFields& d) {
  d.allow_only({"driver", "address", "port", "counts_per_newton", "counts_per_newton_metre", "link_timeout",
                "first_record_timeout", "bias_on_activate"});
  drivers::RdtSensorConfig c;
  c.address = d.text("address", c.address);
  c.port = static_cast<std::uint16_t>(d.integer_in("port", c.port, 1, 65535));
  c.counts_per_unit.force = d.number_in("counts_per_newton", c.counts_per_unit.force, 1e-9, 1e12);
  c.counts_per_unit.torque = d.number_in("counts_per_newton_metre", c.counts_per_unit.torque, 1e-9, 1e12);
  c.link_timeout = d.number_in("link_timeout", c.link_timeout, 1e-4, 10.0);
  c.first_record_timeout = d.number_in("first_record_timeout", c.first_record_timeout, 1e-3, 60.0);
  c.bias_on_activate = d.boolean("bias_on_activate", c.bias_on_activate);
  return c;
}

drivers::VideoCaptureStereoConfig video_capture_config(const YamlFields& d) {
  d.allow_only({"driver", "left", "right", "calibration", "full_readout_factor", "frame_rate"});
  drivers::VideoCaptureStereoConfig c;
  c.left_source = d.text("left", c.left_source);
  c.right_source = d.text("right", c.right_source);
  c.calibration_file = d.text("calibration", "");
  if (c.calibration_file.empty()) d.fail("calibration", "the cameras' calibration.json is required");
  c.full_readout_factor = d.integer_in("full_readout_factor", c.full_readout_factor, 1, 8);
  c.frame_rate = d.number_in("frame_rate", c.frame_rate, 0.0, 1000.0);
  return c;
}

LcmRobotOptions lcm_robot_options(const YAML::Node& config, const std::string& source) {
  const YamlFields f(config.IsDefined() && !config.IsNull() ? config : YAML::Node(YAML::NodeType::Map),
                     source.empty() ? "lcm backend configuration" : source, "");
  f.allow_only({"provider", "channel_prefix", "connect_timeout", "link_timeout", "control_period", "command_hold",
                "calibration", "force_range", "torque_range", "gripper_max_force", "wrist_sensor", "camera", "laser",
                "laser_mount"});
  LcmRobotOptions o;
  o.provider = f.text("provider", o.provider);
  o.channel_prefix = f.text("channel_prefix", o.channel_prefix);
  o.connect_timeout = f.number_in("connect_timeout", o.connect_timeout, 1e-3, 600.0);
  o.link_timeout = f.number_in("link_timeout", o.link_timeout, 1e-3, 60.0);
  o.control_period = f.number_in("control_period", o.control_period, 0.0005, 0.02);
  o.command_hold = f.number_in("command_hold", o.command_hold, 0.0, 1.0);
  o.calibration = f.text("calibration", o.calibration);
  o.force_range = f.number_in("force_range", o.force_range, 1e-3, 1e5);
  o.torque_range = f.number_in("torque_range", o.torque_range, 1e-3, 1e5);
  o.gripper_max_force = f.number_in("gripper_max_force", o.gripper_max_force, 1e-3, 1e4);
  o.laser = f.boolean("laser", o.laser);
  const std::array<double, 3> mount =
      f.numbers<3>("laser_mount", {o.laser_mount.x, o.laser_mount.y, o.laser_mount.yaw * 180.0 / M_PI});
  if (std::abs(mount[0]) > 2.0 || std::abs(mount[1]) > 2.0 || std::abs(mount[2]) > 180.0)
    f.fail("laser_mount", "must be [x, y, yaw]: within 2 m of the base's centre, yaw in [-180, 180] degrees");
  o.laser_mount = {mount[0], mount[1], mount[2] * M_PI / 180.0};
  o.rdt_wrist_sensor = device_driver<drivers::RdtSensorConfig>(f, "wrist_sensor", "rdt", rdt_config);
  o.video_capture_camera =
      device_driver<drivers::VideoCaptureStereoConfig>(f, "camera", "video_capture", video_capture_config);
  return o;
}

void register_lcm_backend(hal::BackendRegistry& registry) {
  registry.add("lcm", [](const YAML::Node& config, const std::string& source) {
    return make_lcm_robot(lcm_robot_options(config, source));
  });
}

}  // namespace librarian::bridge
