#include "librarian/bridge/robot_server.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "librarian/bridge/lcm_link.h"
#include "librarian/bridge/lcm_robot.h"
#include "librarian/kinematics/librarian_arm.h"
#include "librarian_msgs/arm_command_t.hpp"
#include "librarian_msgs/arm_status_t.hpp"
#include "librarian_msgs/emergency_stop_t.hpp"
#include "librarian_msgs/step_request_t.hpp"
#include "support/fake_robot.h"
#include "support/input_error.h"
#include "support/served_robot.h"
#include "support/warning_guard.h"

namespace librarian::bridge {
namespace {

using librarian_msgs::arm_status_t;
using testing::ServedRobot;

const kinematics::ArmModel& arm_model() {
  static const kinematics::ArmModel arm = kinematics::librarian_arm_model();
  return arm;
}

Eigen::VectorXd start_q() { return Eigen::VectorXd::Constant(7, 0.2); }

// a fake robot, started, with its world
struct Served {
  std::shared_ptr<testing::FakeWorld> world = std::make_shared<testing::FakeWorld>();
  hal::Robot robot;
  explicit Served(const Eigen::VectorXd& q = start_q()) : robot(testing::make_fake_robot(world, arm_model(), q)) {
    robot.start();
  }
  ~Served() { robot.stop(); }
};

RobotServerOptions options(Stepping stepping) {
  RobotServerOptions o;
  o.channel_prefix = testing::unique_channel_prefix();
  o.provider = testing::test_provider();
  o.stepping = stepping;
  return o;
}

// a client robot of `server`, started
hal::Robot started_client(const ServedRobot& server, double link_timeout = 1.0) {
  hal::Robot client = make_lcm_robot(server.client_options(link_timeout));
  client.start();
  EXPECT_EQ(client.read_all(client.clock->now(), hal::Duration(0.002)), hal::ReturnStatus::ok);
  return client;
}

// `cycles` control cycles of `velocity` on the client: read, command, write, wait
hal::ReturnStatus drive(hal::Robot& client, const Eigen::VectorXd& velocity, int cycles) {
  for (int i = 0; i < cycles; ++i) {
    if (client.read_all(client.clock->now(), hal::Duration(0.002)) != hal::ReturnStatus::ok)
      return hal::ReturnStatus::error;
    if (client.arm->set_velocity_command(velocity) != hal::ReturnStatus::ok) return hal::ReturnStatus::error;
    if (client.write_all(client.clock->now(), hal::Duration(0.002)) != hal::ReturnStatus::ok)
      return hal::ReturnStatus::error;
    if (client.clock->wait_until(client.clock->now() + hal::Duration(0.002)) != hal::ReturnStatus::ok)
      return hal::ReturnStatus::error;
  }
  return client.read_all(client.clock->now(), hal::Duration(0.002));
}

TEST(RobotServerTest, ALockstepClientMovesTheArmStepForStep) {
  Served s;
  ServedRobot server(s.robot, options(Stepping::lockstep));
  hal::Robot client = started_client(server);
  EXPECT_TRUE(client.arm->joint_state().position.isApprox(start_q()));
  Eigen::VectorXd v = Eigen::VectorXd::Zero(7);
  v[1] = 0.1;
  ASSERT_EQ(drive(client, v, 100), hal::ReturnStatus::ok);
  // 100 cycles of 2 ms at 0.1 rad/s: 0.02 rad, and 0.2 s of robot time
  EXPECT_NEAR(client.arm->joint_state().position[1] - 0.2, 0.02, 1e-9);
  EXPECT_NEAR(client.clock->now().count(), 0.2, 1e-6);
  client.stop();
  const ServeReport& report = server.stop();
  EXPECT_EQ(report.steps, 100);
  EXPECT_EQ(report.refused_commands, 0);
  EXPECT_EQ(report.received.malformed + report.received.out_of_order, 0);
}

TEST(RobotServerTest, ALockstepStepWaitsForItsCommandAndCountsOneThatNeverCame) {
  testing::AllowWarnings expected;  // the server says the command was lost
  Served s;
  const RobotServerOptions o = options(Stepping::lockstep);
  ServedRobot server(s.robot, o);
  LcmLink link(o.provider, o.channel_prefix);
  librarian_msgs::step_request_t step{};
  step.target_utime = 2000;
  step.arm_command_sequence = 999;  // a command that was never sent
  link.publish(messages::kStepRequest, step);
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  const ServeReport& report = server.stop();
  EXPECT_EQ(report.lost_commands, 1);
  EXPECT_EQ(report.steps, 1);  // and the step went on
}

TEST(RobotServerTest, TheCamerasLatchAFrameOnTheClientsTrigger) {
  Served s;
  s.world->left.setTo(cv::Scalar(10, 20, 30));
  ServedRobot server(s.robot, options(Stepping::lockstep));
  hal::Robot client = started_client(server);
  EXPECT_EQ(client.camera->calibration().left.width, 640);
  ASSERT_EQ(client.camera->grab(), hal::ReturnStatus::ok);
  cv::Mat left;
  ASSERT_EQ(client.camera->retrieve(hal::CameraSide::left, left), hal::ReturnStatus::ok);
  EXPECT_EQ(left.cols, 640);
  EXPECT_EQ(left.at<cv::Vec3b>(5, 5), cv::Vec3b(10, 20, 30));
  ASSERT_EQ(client.camera->set_readout(hal::Readout::full), hal::ReturnStatus::ok);
  ASSERT_EQ(client.camera->grab(), hal::ReturnStatus::ok);
  ASSERT_EQ(client.camera->retrieve(hal::CameraSide::right, left), hal::ReturnStatus::ok);
  EXPECT_EQ(left.cols, 1280);
  client.stop();
  EXPECT_EQ(server.stop().frames, 2);
}

TEST(RobotServerTest, TheLasersSweepsAreServedAtTheirRateEachTakenOnce) {
  auto world = std::make_shared<testing::FakeWorld>();
  world->laser_range = 2.5;
  hal::Robot served = testing::make_fake_robot(world, arm_model(), start_q());
  served.start();
  ServedRobot server(served, options(Stepping::lockstep));
  hal::Robot client = started_client(server);
  ASSERT_TRUE(client.laser);
  EXPECT_DOUBLE_EQ(client.laser->mount().x, 0.25);
  int taken = 0;
  hal::LaserScan scan;
  for (int cycle = 0; cycle < 250; ++cycle) {  // 0.5 s
    ASSERT_EQ(drive(client, Eigen::VectorXd::Zero(7), 1), hal::ReturnStatus::ok);
    if (!client.laser->take_scan(scan)) continue;
    ++taken;
    ASSERT_EQ(scan.ranges.size(), 5u);
    EXPECT_FLOAT_EQ(static_cast<float>(scan.ranges[2]), 2.5f);
    EXPECT_NEAR(scan.bearing(4), M_PI / 2.0, 1e-6);
    // a sweep of this instant: its stamp is the robot's time, at most a cycle behind
    EXPECT_NEAR(scan.stamp.count(), client.clock->now().count(), 0.0021);
  }
  // the first, served at the start, and one each 0.1 s of the 0.5 s
  EXPECT_EQ(taken, 6);
  EXPECT_FALSE(client.laser->take_scan(scan));  // none new
  client.stop();
  server.stop();
  served.stop();
}

TEST(RobotServerTest, AClientThatExpectsALaserWhereTheRobotHasNoneSaysWhatItWaitedFor) {
  Served s;  // no laser
  ServedRobot server(s.robot, options(Stepping::lockstep));
  LcmRobotOptions o = server.client_options();
  o.laser = true;
  o.connect_timeout = 0.3;
  hal::Robot client = make_lcm_robot(o);
  try {
    client.start();
    FAIL() << "started without a laser's sweep";
  } catch (const hal::SetupError& e) {
    EXPECT_NE(std::string(e.what()).find("LIBRARIAN_LASER_SCAN"), std::string::npos) << e.what();
  }
}

// a raw arm command on the server's channel, as a faulty or hostile client sends it
void send_command(LcmLink& link, const Eigen::VectorXd& position, const Eigen::VectorXd& velocity) {
  librarian_msgs::arm_command_t m{};
  for (int j = 0; j < 7; ++j) {
    m.position[j] = position[j];
    m.velocity[j] = velocity[j];
  }
  link.publish(messages::kArmCommand, m);
}

// waits until the fake arm's status on `link` says `fault`
bool wait_for_fault(LcmLink& link, std::int32_t fault, std::chrono::milliseconds within) {
  std::int32_t seen = -1;
  link.subscribe<arm_status_t>(messages::kArmStatus, [&](const arm_status_t& m) { seen = m.fault; });
  const auto deadline = std::chrono::steady_clock::now() + within;
  while (seen != fault && std::chrono::steady_clock::now() < deadline) link.handle(std::chrono::milliseconds(10));
  return seen == fault;
}

TEST(RobotServerTest, NonFiniteOverLimitAndFarFromTheStateCommandsAreRefused) {
  testing::AllowWarnings expected;  // the server says what it refused
  Served s;
  const RobotServerOptions o = options(Stepping::paced);
  ServedRobot server(s.robot, o);
  LcmLink link(o.provider, o.channel_prefix);
  Eigen::VectorXd v = Eigen::VectorXd::Zero(7);
  v[0] = std::nan("");
  send_command(link, start_q(), v);
  EXPECT_TRUE(wait_for_fault(link, arm_status_t::FAULT_COMMAND_REFUSED, std::chrono::milliseconds(2000)));
  v[0] = 100.0;  // far beyond S1's limit
  send_command(link, start_q(), v);
  v[0] = 0.0;
  send_command(link, start_q() + Eigen::VectorXd::Constant(7, 0.5), v);  // the start guard's
  link.handle(std::chrono::milliseconds(200));
  // a malformed datagram is counted and dropped
  const std::vector<std::uint8_t> garbage(40, 0xAB);
  link.publish_bytes(messages::kArmCommand, garbage);
  link.handle(std::chrono::milliseconds(200));
  const ServeReport& report = server.stop();
  EXPECT_EQ(report.refused_commands, 3);
  EXPECT_EQ(report.received.malformed, 1);
  // nothing moved
  EXPECT_TRUE(s.robot.arm->joint_state().position.isApprox(start_q()));
}

TEST(RobotServerTest, ACommandBeyondAJointLimitIsRefusedAndOneBackInsideIsTaken) {
  testing::AllowWarnings expected;  // the server says what it refused
  // S2 at its upper limit, less half a milliradian
  const double upper = arm_model().limits()[1].upper;
  Eigen::VectorXd q = start_q();
  q[1] = upper - 0.0005;
  Served s(q);
  RobotServerOptions o = options(Stepping::paced);
  o.joint_limits = arm_model().limits();
  ServedRobot server(s.robot, o);
  LcmLink link(o.provider, o.channel_prefix);
  Eigen::VectorXd v = Eigen::VectorXd::Zero(7);
  v[1] = 0.05;  // further out: refused
  send_command(link, q, v);
  EXPECT_TRUE(wait_for_fault(link, arm_status_t::FAULT_JOINT_LIMIT, std::chrono::milliseconds(2000)));
  Eigen::VectorXd beyond = q;
  beyond[1] = upper + 0.01;  // a reference past the limit, though near the measured joints: refused
  send_command(link, beyond, Eigen::VectorXd::Zero(7));
  link.handle(std::chrono::milliseconds(100));
  v[1] = -0.05;  // back inside: taken
  send_command(link, q, v);
  EXPECT_TRUE(wait_for_fault(link, arm_status_t::FAULT_NONE, std::chrono::milliseconds(2000)));
  const ServeReport& report = server.stop();
  EXPECT_EQ(report.refused_commands, 2);
  EXPECT_LE(s.robot.arm->joint_state().position[1], upper);
}

TEST(RobotServerTest, WithoutAFreshCommandTheArmStopsWithinTheDeadline) {
  testing::AllowWarnings expected;  // the server says the arm stopped
  Served s;
  const RobotServerOptions o = options(Stepping::paced);
  ServedRobot server(s.robot, o);
  LcmLink link(o.provider, o.channel_prefix);
  Eigen::VectorXd v = Eigen::VectorXd::Zero(7);
  v[2] = 0.2;
  send_command(link, start_q(), v);
  EXPECT_TRUE(wait_for_fault(link, arm_status_t::FAULT_COMMAND_EXPIRED, std::chrono::milliseconds(2000)));
  const ServeReport& report = server.stop();
  EXPECT_EQ(report.expirations, 1);
  // it moved for at most the deadline's 3 cycles of 2 ms (and the one it arrived in)
  const double moved = s.robot.arm->joint_state().position[2] - 0.2;
  EXPECT_GT(moved, 0.0);
  EXPECT_LE(moved, 0.2 * 0.002 * 4 + 1e-9);
}

TEST(RobotServerTest, APacedRobotBehindTheWallClockStandsStillRatherThanRacingToCatchUp) {
  testing::AllowWarnings expected;  // the arm's commands expire once the client has stopped
  Served s;
  s.world->grab_wall_time = 0.3;  // a render that holds the server's thread
  ServedRobot server(s.robot, options(Stepping::paced));
  hal::Robot client = started_client(server);
  ASSERT_EQ(drive(client, Eigen::VectorXd::Zero(7), 5), hal::ReturnStatus::ok);
  ASSERT_EQ(client.camera->grab(), hal::ReturnStatus::ok);
  ASSERT_EQ(client.read_all(client.clock->now(), hal::Duration(0.002)), hal::ReturnStatus::ok);
  // racing, the robot would be the render's 0.3 s past the frame by now
  EXPECT_LT((client.clock->now() - client.camera->grab_stamp()).count(), 0.15);
  ASSERT_EQ(drive(client, Eigen::VectorXd::Zero(7), 5), hal::ReturnStatus::ok);
  client.stop();
  const ServeReport& report = server.stop();
  EXPECT_GE(report.slips, 1);
  EXPECT_GE(report.slipped_time, 0.25);
}

// cycles of `velocity` whatever the reads say: commands and steps go on
void push(hal::Robot& client, const Eigen::VectorXd& velocity, int cycles) {
  for (int i = 0; i < cycles; ++i) {
    client.read_all(client.clock->now(), hal::Duration(0.002));
    client.arm->set_velocity_command(velocity);
    client.write_all(client.clock->now(), hal::Duration(0.002));
    client.clock->wait_until(client.clock->now() + hal::Duration(0.002));
  }
  client.read_all(client.clock->now(), hal::Duration(0.002));
}

// reads until they succeed (the server's word arrives on its own thread's time), up to 1 s
bool reads_again(hal::Robot& client) {
  for (int i = 0; i < 100; ++i) {
    if (client.read_all(client.clock->now(), hal::Duration(0.002)) == hal::ReturnStatus::ok) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

TEST(RobotServerTest, TheEmergencyStopHaltsTheArmUntilReleasedAndGuardedAgain) {
  testing::AllowWarnings expected;  // the server and the client report the stop
  Served s;
  ServedRobot server(s.robot, options(Stepping::lockstep));
  hal::Robot client = started_client(server);
  LcmLink operator_link(testing::test_provider(), server.prefix());
  Eigen::VectorXd v = Eigen::VectorXd::Zero(7);
  v[3] = 0.1;
  ASSERT_EQ(drive(client, v, 10), hal::ReturnStatus::ok);
  librarian_msgs::emergency_stop_t stop{};
  stop.stop = true;
  stop.source = "operator";
  operator_link.publish(messages::kEmergencyStop, stop);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(client.read_all(client.clock->now(), hal::Duration(0.002)), hal::ReturnStatus::error);
  // commands and steps go on, the arm does not move
  const double held = client.arm->joint_state().position[3];
  push(client, v, 20);
  EXPECT_EQ(client.arm->joint_state().position[3], held);
  EXPECT_NEAR(client.clock->now().count(), 0.06, 1e-6);
  stop.stop = false;
  operator_link.publish(messages::kEmergencyStop, stop);
  ASSERT_TRUE(reads_again(client));
  ASSERT_EQ(drive(client, v, 10), hal::ReturnStatus::ok);
  EXPECT_GT(client.arm->joint_state().position[3], held);
  client.stop();
  EXPECT_EQ(server.stop().emergency_stops, 1);
}

TEST(RobotServerTest, AForceAboveTheLimitFreezesTheArmUntilItIsBelowAgain) {
  testing::AllowWarnings expected;  // the server says it froze the arm
  Served s;
  ServedRobot server(s.robot, options(Stepping::lockstep));
  hal::Robot client = started_client(server);
  Eigen::VectorXd v = Eigen::VectorXd::Zero(7);
  v[4] = 0.1;
  ASSERT_EQ(drive(client, v, 5), hal::ReturnStatus::ok);
  s.world->force = Eigen::Vector3d(0.0, 0.0, 160.0);  // pressed past the 150 N limit
  EXPECT_EQ(drive(client, v, 5), hal::ReturnStatus::error);
  const double held = client.arm->joint_state().position[4];
  push(client, v, 10);
  EXPECT_EQ(client.arm->joint_state().position[4], held);
  s.world->force = Eigen::Vector3d(0.0, 0.0, 20.0);
  push(client, v, 3);  // a command passes the guard, and the force is below the limit
  ASSERT_EQ(drive(client, v, 10), hal::ReturnStatus::ok);
  EXPECT_GT(client.arm->joint_state().position[4], held);
  client.stop();
  const ServeReport& report = server.stop();
  EXPECT_EQ(report.force_freezes, 1);
  EXPECT_DOUBLE_EQ(report.peak_force, 160.0);
}

TEST(RobotServerTest, AnAccelerationLimitWhenSetRefusesAVelocityStep) {
  testing::AllowWarnings expected;  // the server says what it refused
  Served s;
  RobotServerOptions o = options(Stepping::lockstep);
  o.max_joint_acceleration = 20.0;
  ServedRobot server(s.robot, o);
  hal::Robot client = started_client(server);
  Eigen::VectorXd v = Eigen::VectorXd::Zero(7);
  v[1] = 0.02;  // 10 rad/s^2 from rest over 2 ms: taken
  ASSERT_EQ(drive(client, v, 3), hal::ReturnStatus::ok);
  v[1] = 0.2;  // 90 rad/s^2: refused
  EXPECT_EQ(drive(client, v, 3), hal::ReturnStatus::error);
  client.stop();
  EXPECT_GE(server.stop().refused_commands, 1);
}

TEST(RobotServerTest, ALinkThatGoesQuietEndsTheClientsCycleWithinTheTimeout) {
  testing::AllowWarnings expected;  // the client logs the lost link
  Served s;
  ServedRobot server(s.robot, options(Stepping::lockstep));
  hal::Robot client = started_client(server, 0.3);
  ASSERT_EQ(drive(client, Eigen::VectorXd::Zero(7), 5), hal::ReturnStatus::ok);
  server.stop();
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(drive(client, Eigen::VectorXd::Zero(7), 5), hal::ReturnStatus::error);
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(waited, 1.0);
  ASSERT_TRUE(find_lcm_link(client));
  EXPECT_TRUE(find_lcm_link(client)->lost());
  // every read after is an error too, at once
  EXPECT_EQ(client.read_all(client.clock->now(), hal::Duration(0.002)), hal::ReturnStatus::error);
}

TEST(RobotServerTest, AClientWithNoRobotToTalkToIsASetupErrorNamingTheChannel) {
  LcmRobotOptions o;
  o.channel_prefix = testing::unique_channel_prefix();
  o.provider = testing::test_provider();
  o.connect_timeout = 0.2;
  hal::Robot client = make_lcm_robot(o);
  try {
    client.start();
    FAIL() << "started with nothing on the link";
  } catch (const hal::SetupError& e) {
    EXPECT_NE(std::string(e.what()).find(o.channel_prefix + "LIBRARIAN_"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("librarian twin"), std::string::npos) << e.what();
  }
}

TEST(RobotServerTest, OptionsOutOfRangeAreInputErrors) {
  Served s;
  RobotServerOptions o = options(Stepping::paced);
  o.pace = 0.0;
  EXPECT_THROW(RobotServer(s.robot, o), InputError);
  o = options(Stepping::paced);
  o.expiry_cycles = 0;
  EXPECT_THROW(RobotServer(s.robot, o), InputError);
  o = options(Stepping::paced);
  o.channel_prefix = "no spaces";
  EXPECT_THROW(RobotServer(s.robot, o), InputError);
  o = options(Stepping::paced);
  o.joint_limits = {arm_model().limits()[0]};  // one joint of seven
  EXPECT_THROW(RobotServer(s.robot, o), InputError);
}

}  // namespace
}  // namespace librarian::bridge
