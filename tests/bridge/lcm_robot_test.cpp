#include "librarian/bridge/lcm_robot.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <optional>
#include <thread>

#include "librarian/bridge/conversions.h"
#include "librarian/bridge/lcm_link.h"
#include "librarian/kinematics/librarian_arm.h"
#include "librarian_msgs/camera_trigger_t.hpp"
#include "support/fake_rdt_sensor.h"
#include "support/fake_robot.h"
#include "support/input_error.h"
#include "support/served_robot.h"
#include "support/warning_guard.h"

namespace librarian::bridge {
namespace {

using ::testing::HasSubstr;

TEST(LcmRobotTest, TheDefaultsTalkToATwinOnThisMachine) {
  const LcmRobotOptions o = lcm_robot_options(YAML::Node(), "");
  EXPECT_EQ(o.provider, std::string(messages::kLoopbackProvider));
  EXPECT_NE(o.provider.find("ttl=0"), std::string::npos);
  EXPECT_EQ(o.channel_prefix, "");
  EXPECT_DOUBLE_EQ(o.link_timeout, 1.0);
  // the librarian's laser, where the simulator mounts it
  EXPECT_TRUE(o.laser);
  EXPECT_DOUBLE_EQ(o.laser_mount.x, 0.25);
}

TEST(LcmRobotTest, TheConfigurationIsReadKeyByKeyAndBadKeysNameTheFile) {
  const LcmRobotOptions o = lcm_robot_options(YAML::Load("{channel_prefix: ROBOT_A_, link_timeout: 0.5}"), "r.yaml");
  EXPECT_EQ(o.channel_prefix, "ROBOT_A_");
  EXPECT_DOUBLE_EQ(o.link_timeout, 0.5);
  EXPECT_THAT(testing::input_error_of([] { lcm_robot_options(YAML::Load("{link_timout: 1}"), "r.yaml"); }),
              HasSubstr("r.yaml"));
  EXPECT_THAT(testing::input_error_of([] { lcm_robot_options(YAML::Load("{link_timeout: 0}"), "r.yaml"); }),
              HasSubstr("link_timeout"));
  const LcmRobotOptions mounted =
      lcm_robot_options(YAML::Load("{laser: true, laser_mount: [0.3, -0.1, 90]}"), "r.yaml");
  EXPECT_TRUE(mounted.laser);
  EXPECT_DOUBLE_EQ(mounted.laser_mount.x, 0.3);
  EXPECT_NEAR(mounted.laser_mount.yaw, M_PI / 2.0, 1e-12);
  EXPECT_FALSE(lcm_robot_options(YAML::Load("{laser: false}"), "r.yaml").laser);
  EXPECT_THAT(testing::input_error_of([] { lcm_robot_options(YAML::Load("{laser_mount: [0, 0]}"), "r.yaml"); }),
              HasSubstr("laser_mount"));
  EXPECT_THAT(testing::input_error_of([] { lcm_robot_options(YAML::Load("{laser_mount: [3, 0, 0]}"), "r.yaml"); }),
              HasSubstr("laser_mount"));
  LcmRobotOptions spaced;
  spaced.channel_prefix = "a b";
  EXPECT_THAT(testing::input_error_of([&] { make_lcm_robot(spaced); }), HasSubstr("letters, digits"));
}

TEST(LcmRobotTest, TheBackendIsRegisteredAsLcm) {
  hal::BackendRegistry registry;
  register_lcm_backend(registry);
  EXPECT_TRUE(registry.has("lcm"));
  const hal::Robot robot = registry.create("lcm", YAML::Load("{connect_timeout: 0.1}"));
  EXPECT_TRUE(find_lcm_link(robot));
  EXPECT_FALSE(find_lcm_link(robot)->lost());
}

TEST(LcmRobotTest, EachDevicesDriverIsNamedInTheConfigurationAndLcmByDefault) {
  const LcmRobotOptions o = lcm_robot_options(
      YAML::Load("{wrist_sensor: {driver: rdt, address: 10.0.0.2, port: 49153, counts_per_newton: 1000},"
                 " camera: {driver: video_capture, left: /dev/video2, right: /dev/video3, calibration: c.json}}"),
      "r.yaml");
  ASSERT_TRUE(o.rdt_wrist_sensor);
  EXPECT_EQ(o.rdt_wrist_sensor->address, "10.0.0.2");
  EXPECT_EQ(o.rdt_wrist_sensor->port, 49153);
  EXPECT_DOUBLE_EQ(o.rdt_wrist_sensor->counts_per_unit.force, 1000.0);
  ASSERT_TRUE(o.video_capture_camera);
  EXPECT_EQ(o.video_capture_camera->left_source, "/dev/video2");
  EXPECT_EQ(o.video_capture_camera->calibration_file, "c.json");
  const LcmRobotOptions lcm = lcm_robot_options(YAML::Load("{wrist_sensor: {driver: lcm}}"), "r.yaml");
  EXPECT_FALSE(lcm.rdt_wrist_sensor);
  EXPECT_FALSE(lcm.video_capture_camera);
  EXPECT_THAT(testing::input_error_of([] { lcm_robot_options(YAML::Load("{camera: {driver: v4l}}"), "r.yaml"); }),
              HasSubstr("lcm or video_capture"));
  EXPECT_THAT(testing::input_error_of(
                  [] { lcm_robot_options(YAML::Load("{camera: {driver: video_capture, left: a}}"), "r.yaml"); }),
              HasSubstr("calibration"));
  EXPECT_THAT(testing::input_error_of(
                  [] { lcm_robot_options(YAML::Load("{wrist_sensor: {driver: rdt, adress: x}}"), "r.yaml"); }),
              HasSubstr("adress"));
}

TEST(LcmRobotTest, AWristSensorReadDirectlyOverRdtServesBesideTheLinksDevices) {
  auto world = std::make_shared<testing::FakeWorld>();
  const kinematics::ArmModel arm = kinematics::librarian_arm_model();
  hal::Robot served = testing::make_fake_robot(world, arm, Eigen::VectorXd::Zero(7));
  served.start();
  testing::FakeRdtSensor sensor;
  sensor.set_counts({2'000'000, 0, -1'000'000, 0, 0, 500'000});
  RobotServerOptions so;
  so.channel_prefix = testing::unique_channel_prefix();
  so.provider = testing::test_provider();
  so.stepping = Stepping::lockstep;
  {
    testing::ServedRobot server(served, so);
    LcmRobotOptions o = server.client_options();
    o.rdt_wrist_sensor = drivers::RdtSensorConfig{};
    o.rdt_wrist_sensor->address = "127.0.0.1";
    o.rdt_wrist_sensor->port = sensor.port();
    o.rdt_wrist_sensor->bias_on_activate = false;
    hal::Robot client = make_lcm_robot(o);
    EXPECT_EQ(client.wrist_sensor->name(), "rdt wrist sensor");
    client.start();
    for (int i = 0; i < 50 && client.wrist_sensor->wrench().force.x() == 0.0; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      client.read_all(client.clock->now(), hal::Duration(0.002));
    }
    EXPECT_DOUBLE_EQ(client.wrist_sensor->wrench().force.x(), 2.0);
    EXPECT_DOUBLE_EQ(client.wrist_sensor->wrench().force.z(), -1.0);
    EXPECT_EQ(client.arm->dof(), 7);  // the arm still over the link
    client.stop();
    server.stop();
  }
  served.stop();
}

TEST(LcmRobotTest, CommandsTheArmCannotTakeAreRefusedBeforeTheyGoOut) {
  auto world = std::make_shared<testing::FakeWorld>();
  const kinematics::ArmModel arm = kinematics::librarian_arm_model();
  hal::Robot served = testing::make_fake_robot(world, arm, Eigen::VectorXd::Zero(7));
  served.start();
  RobotServerOptions so;
  so.channel_prefix = testing::unique_channel_prefix();
  so.provider = testing::test_provider();
  so.stepping = Stepping::lockstep;
  {
    testing::ServedRobot server(served, so);
    hal::Robot client = make_lcm_robot(server.client_options());
    client.start();
    EXPECT_EQ(client.arm->dof(), 7);
    Eigen::VectorXd v = Eigen::VectorXd::Zero(7);
    v[0] = std::nan("");
    EXPECT_EQ(client.arm->set_velocity_command(v), hal::ReturnStatus::error);
    v[0] = client.arm->velocity_limits()[0] * 1.01;
    EXPECT_EQ(client.arm->set_velocity_command(v), hal::ReturnStatus::error);
    EXPECT_EQ(client.arm->set_velocity_command(Eigen::VectorXd::Zero(6)), hal::ReturnStatus::error);
    EXPECT_EQ(client.base->set_twist_command({1.0, 0.0, 0.0}), hal::ReturnStatus::error);
    EXPECT_EQ(client.gripper->set_command({0.2, 0.05, 20.0}), hal::ReturnStatus::error);
    client.stop();
    EXPECT_EQ(server.stop().refused_commands, 0);
  }
  served.stop();
}

// a paced fake robot served from a thread, and a client of it, started
struct PacedClient {
  std::shared_ptr<testing::FakeWorld> world = std::make_shared<testing::FakeWorld>();
  const kinematics::ArmModel arm = kinematics::librarian_arm_model();
  hal::Robot served;
  std::unique_ptr<testing::ServedRobot> server;
  hal::Robot client;

  explicit PacedClient(double command_hold = LcmRobotOptions{}.command_hold)
      : served(testing::make_fake_robot(world, arm, Eigen::VectorXd::Constant(7, 0.2))) {
    served.start();
    RobotServerOptions so;
    so.channel_prefix = testing::unique_channel_prefix();
    so.provider = testing::test_provider();
    so.stepping = Stepping::paced;
    so.expiry_cycles = 10;  // 20 ms: a test beside others is no real-time process
    server = std::make_unique<testing::ServedRobot>(served, so);
    LcmRobotOptions co = server->client_options();
    co.command_hold = command_hold;
    client = make_lcm_robot(co);
    client.start();
  }
  ~PacedClient() {
    client.stop();
    server->stop();
    served.stop();
  }
  // `cycles` control cycles of `velocity`: read, command, write, wait; the first that fails
  hal::ReturnStatus drive(const Eigen::VectorXd& velocity, int cycles) {
    const hal::Duration dt(0.002);
    for (int i = 0; i < cycles; ++i) {
      if (client.read_all(client.clock->now(), dt) != hal::ReturnStatus::ok) return hal::ReturnStatus::error;
      client.arm->set_velocity_command(velocity);
      if (client.write_all(client.clock->now(), dt) != hal::ReturnStatus::ok) return hal::ReturnStatus::error;
      client.clock->wait_until(client.clock->now() + dt);
    }
    return client.read_all(client.clock->now(), dt);
  }
  // `seconds` of robot time in which the client sends nothing (a slow, loaded robot's time
  // runs behind the wall clock), then the robot's latest word
  void think(double seconds) {
    const hal::Time until = client.clock->now() + hal::Duration(seconds);
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (client.clock->now() < until && std::chrono::steady_clock::now() < give_up)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    client.clock->wait_until(client.clock->now() + hal::Duration(0.002));
  }
};

Eigen::VectorXd moving() {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(7);
  v[2] = 0.05;
  return v;
}

TEST(LcmRobotTest, AnArmToldToHoldStillMayWaitPastTheDeadlineButAMotionMayNot) {
  testing::AllowWarnings expected;  // the robot says its commands expired
  PacedClient p;
  ASSERT_EQ(p.drive(Eigen::VectorXd::Zero(7), 5), hal::ReturnStatus::ok);
  p.think(0.15);  // 75 cycles, past command_hold: the arm stops, as it already has
  EXPECT_EQ(p.drive(moving(), 20), hal::ReturnStatus::ok);
  EXPECT_EQ(p.drive(Eigen::VectorXd::Zero(7), 5), hal::ReturnStatus::ok);
  EXPECT_EQ(p.drive(moving(), 10), hal::ReturnStatus::ok);
  p.think(0.15);  // a motion's command gone stale past command_hold: the arm stopped short
  EXPECT_EQ(p.client.read_all(p.client.clock->now(), hal::Duration(0.002)), hal::ReturnStatus::error);
  p.client.stop();
  EXPECT_GE(p.server->stop().expirations, 2);
}

TEST(LcmRobotTest, AMotionStalledBetweenItsReadAndItsWriteIsAnErrorAtTheNextRead) {
  testing::AllowWarnings expected;  // the robot says its commands expired
  PacedClient p;
  ASSERT_EQ(p.drive(moving(), 10), hal::ReturnStatus::ok);
  p.think(0.15);  // inside a cycle: read, then the stall, then the write
  p.client.arm->set_velocity_command(moving());
  EXPECT_EQ(p.client.write_all(p.client.clock->now(), hal::Duration(0.002)), hal::ReturnStatus::ok);
  p.client.clock->wait_until(p.client.clock->now() + hal::Duration(0.002));
  EXPECT_EQ(p.client.read_all(p.client.clock->now(), hal::Duration(0.002)), hal::ReturnStatus::error);
}

TEST(LcmRobotTest, AMotionResumedFromRestAndThenStalledIsAnError) {
  testing::AllowWarnings expected;  // the robot says its commands expired
  PacedClient p;
  ASSERT_EQ(p.drive(Eigen::VectorXd::Zero(7), 5), hal::ReturnStatus::ok);
  p.think(0.15);  // at rest past the deadline: excused, and the arm still reports it
  ASSERT_EQ(p.client.read_all(p.client.clock->now(), hal::Duration(0.002)), hal::ReturnStatus::ok);
  p.client.arm->set_velocity_command(moving());  // one command of a motion, then nothing
  ASSERT_EQ(p.client.write_all(p.client.clock->now(), hal::Duration(0.002)), hal::ReturnStatus::ok);
  p.think(0.15);
  EXPECT_EQ(p.client.read_all(p.client.clock->now(), hal::Duration(0.002)), hal::ReturnStatus::error);
}

TEST(LcmRobotTest, AMotionsCommandStaysFreshWhileTheClientWaitsForAFrame) {
  testing::AllowWarnings expected;  // the server says its cameras failed
  PacedClient p(0.3);
  p.world->camera_fails = true;  // the test sends the frame, late, as a camera's exposure is
  LcmLink camera(p.server->client_options().provider, p.server->prefix());
  std::optional<librarian_msgs::camera_trigger_t> trigger;
  camera.subscribe<librarian_msgs::camera_trigger_t>(messages::kCameraTrigger,
                                                     [&](const librarian_msgs::camera_trigger_t& m) { trigger = m; });
  std::thread late_frame([&] {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (!trigger && std::chrono::steady_clock::now() < give_up) camera.handle(std::chrono::milliseconds(10));
    if (!trigger) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));  // 50 control cycles, within command_hold
    const cv::Mat image(240, 640, CV_8UC3, cv::Scalar(60, 60, 60));
    librarian_msgs::stereo_image_t pair =
        to_stereo_image(image, image, from_utime(trigger->utime), hal::Readout::decimated);
    camera.publish(messages::kStereo, pair);
  });
  EXPECT_EQ(p.drive(moving(), 10), hal::ReturnStatus::ok);
  EXPECT_EQ(p.client.camera->grab(), hal::ReturnStatus::ok);
  late_frame.join();
  EXPECT_EQ(p.drive(moving(), 10), hal::ReturnStatus::ok);
  EXPECT_EQ(p.drive(Eigen::VectorXd::Zero(7), 5), hal::ReturnStatus::ok);
  // the arm moved on through the wait: some 70 cycles at 0.05 rad/s (30 had it stopped)
  EXPECT_GT(p.client.arm->joint_state().position[2] - 0.2, 0.05 * 0.002 * 50);
}

}  // namespace
}  // namespace librarian::bridge
