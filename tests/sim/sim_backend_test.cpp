#include "librarian/sim/sim_backend.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "librarian/common/error.h"
#include "librarian/common/seed_streams.h"
#include "librarian/common/units.h"
#include "librarian/sim/camera_errors.h"
#include "support/paths.h"

namespace librarian::sim {
namespace {

hal::Robot make_default_robot() {
  hal::BackendRegistry registry;
  register_sim_backend(registry);
  YAML::Node config(YAML::NodeType::Map);
  config["gl"] = "osmesa";
  config["scene"] = (testing::source_dir() / "scenes/plain_shelf.yaml").string();
  return registry.create("sim", config);
}

// the plain shelf with a perfect camera: no calibration error, noise or blur
hal::Robot make_exact_camera_robot() {
  SimBackendOptions options;
  options.scene = scene::load_scene_file(testing::source_dir() / "scenes/plain_shelf.yaml");
  options.scene.camera.errors = scene::CameraErrors{0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  return make_sim_robot(std::make_shared<SimSession>(options));
}

TEST(SimBackendTest, RegistersSimAndChecksItsConfiguration) {
  hal::BackendRegistry registry;
  register_sim_backend(registry);
  EXPECT_EQ(registry.names(), std::vector<std::string>{"sim"});
  YAML::Node config = YAML::Load("{secne: x.yaml}");
  EXPECT_THAT([&] { registry.create("sim", config); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("unknown key 'secne'")));
  EXPECT_THROW(registry.create("sim", YAML::Load("{scene: /nonexistent.yaml}")), InputError);
  EXPECT_THROW(registry.create("sim", YAML::Load("{gl: directx}")), InputError);
  // a configuration from a file is named by it
  EXPECT_THAT([&] { registry.create("sim", YAML::Load("{secne: x.yaml}"), "robot.yaml"); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("robot.yaml:1:")));
}

// a grasp asks for its book's place: the books free are those around it (dynamic_radius),
// not around the scene's view target
TEST(SimBackendTest, ThePhysicsCentreFreesTheBooksAroundIt) {
  hal::BackendRegistry registry;
  register_sim_backend(registry);
  const auto far_book = [](const scene::GeneratedLibrary& library) {
    for (const scene::GeneratedBook& b : library.books) {
      if (!b.flags.missing && std::abs(b.position[1]) > 0.9) return b;
    }
    throw std::logic_error("no book 0.9 m to a side");
  };
  const hal::Robot plain = registry.create("sim", YAML::Node(YAML::NodeType::Map));
  const scene::GeneratedBook book = far_book(find_session(plain)->ground_truth().library);
  ASSERT_FALSE(book.dynamic);
  YAML::Node config(YAML::NodeType::Map);
  for (const double x : book.position) config["physics_centre"].push_back(x);
  const hal::Robot centred = registry.create("sim", config);
  int free_books = 0;
  for (const scene::GeneratedBook& b : find_session(centred)->ground_truth().library.books) {
    if (b.flags.missing) continue;
    const double d = std::hypot(b.position[0] - book.position[0], b.position[1] - book.position[1],
                                b.position[2] - book.position[2]);
    EXPECT_EQ(b.dynamic, d <= 0.5) << b.call_number;
    free_books += b.dynamic ? 1 : 0;
  }
  EXPECT_GT(free_books, 20);
  EXPECT_THAT([&] { registry.create("sim", YAML::Load("{physics_centre: [1, 2]}")); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("physics_centre")));
}

TEST(SimBackendTest, TheSimulatedWorldIsFoundBehindASimRobotOnly) {
  hal::Robot robot = make_default_robot();
  const std::shared_ptr<SimSession> session = find_session(robot);
  ASSERT_NE(session, nullptr);
  EXPECT_GT(session->world().model().get()->nbody, 1);
  EXPECT_EQ(find_session(hal::Robot{}), nullptr);
}

TEST(SimBackendTest, TheLaserSeesTheShelfAheadAtItsRate) {
  hal::Robot robot = make_default_robot();
  robot.start();
  const hal::Duration period(0.002);
  ASSERT_EQ(robot.read_all(robot.clock->now(), period), hal::ReturnStatus::ok);
  hal::LaserScan scan;
  ASSERT_TRUE(robot.laser->take_scan(scan));
  ASSERT_EQ(scan.ranges.size(), 271u);
  // straight ahead (bearing 0, the middle ray), the default scene's shelf front, 1.2 m from
  // the base's centre: 0.95 m from the scanner 0.25 m forward (its boards and boxes nearer)
  const double ahead = scan.ranges[135];
  EXPECT_TRUE(scan.valid(135));
  EXPECT_GT(ahead, 0.5);
  EXPECT_LT(ahead, 1.3);
  // one scan a period: none again until 0.1 s has passed
  EXPECT_FALSE(robot.laser->take_scan(scan));
  robot.clock->wait_until(robot.clock->now() + hal::Duration(0.1));
  ASSERT_EQ(robot.read_all(robot.clock->now(), period), hal::ReturnStatus::ok);
  EXPECT_TRUE(robot.laser->take_scan(scan));
  robot.stop();
}

TEST(SimBackendTest, DevicesFollowTheLifecycleAndReportState) {
  hal::Robot robot = make_default_robot();
  ASSERT_EQ(robot.components().size(), 6u);                   // base, arm, gripper, wrist sensor, camera, laser
  EXPECT_EQ(robot.camera->grab(), hal::ReturnStatus::error);  // not active yet
  robot.start();
  const hal::Duration period(0.002);
  ASSERT_EQ(robot.read_all(robot.clock->now(), period), hal::ReturnStatus::ok);
  EXPECT_EQ(robot.arm->dof(), 7);
  EXPECT_NEAR(robot.arm->joint_state().position[1], units::radians(30.0), 1e-6);  // the scene's start
  EXPECT_NEAR(robot.gripper->gripper_state().width, 0.02, 1e-6);
  EXPECT_EQ(robot.camera->calibration().end_effector_frame, "tcp");
  EXPECT_NEAR(robot.camera->calibration().baseline(), 0.090, 1e-9);
  robot.stop();
  EXPECT_EQ(robot.write_all(robot.clock->now(), period), hal::ReturnStatus::error);
}

TEST(SimBackendTest, RejectsCommandsBeyondTheLimits) {
  hal::Robot robot = make_default_robot();
  robot.start();
  Eigen::VectorXd too_fast = Eigen::VectorXd::Zero(7);
  too_fast[0] = 1.5;  // S1 is limited to 1 rad/s
  EXPECT_EQ(robot.arm->set_velocity_command(too_fast), hal::ReturnStatus::error);
  EXPECT_EQ(robot.arm->set_velocity_command(Eigen::VectorXd::Zero(6)), hal::ReturnStatus::error);
  Eigen::VectorXd nan = Eigen::VectorXd::Zero(7);
  nan[2] = std::nan("");
  EXPECT_EQ(robot.arm->set_velocity_command(nan), hal::ReturnStatus::error);
  EXPECT_EQ(robot.base->set_twist_command({2.0, 0.0, 0.0}), hal::ReturnStatus::error);
  EXPECT_EQ(robot.gripper->set_command({0.5, 0.05, 10.0}), hal::ReturnStatus::error);
  EXPECT_EQ(robot.gripper->set_command({0.05, 0.05, 10.0}), hal::ReturnStatus::ok);
}

TEST(SimBackendTest, BaseDrivesInItsOwnFrame) {
  hal::Robot robot = make_default_robot();
  robot.start();
  const hal::Duration period(0.002);
  hal::Time t = robot.clock->now();
  // turn the base a quarter turn, then drive "forward": it moves along world +y
  for (int i = 0; i < 1000; ++i) {
    robot.read_all(t, period);
    const double yaw = robot.base->odometry().pose.yaw;
    ASSERT_EQ(robot.base->set_twist_command({0.0, 0.0, std::clamp(3.0 * (M_PI / 2 - yaw), -1.0, 1.0)}),
              hal::ReturnStatus::ok);
    robot.write_all(t, period);
    t += period;
    robot.clock->wait_until(t);
  }
  for (int i = 0; i < 500; ++i) {
    robot.read_all(t, period);
    const double yaw = robot.base->odometry().pose.yaw;
    robot.base->set_twist_command({0.2, 0.0, std::clamp(3.0 * (M_PI / 2 - yaw), -1.0, 1.0)});
    robot.write_all(t, period);
    t += period;
    robot.clock->wait_until(t);
  }
  robot.read_all(t, period);
  const hal::Odometry& odometry = robot.base->odometry();
  EXPECT_NEAR(odometry.pose.yaw, M_PI / 2, 0.01);
  EXPECT_NEAR(odometry.pose.y, 0.2, 0.01);
  EXPECT_NEAR(odometry.pose.x, 0.0, 0.01);
  EXPECT_NEAR(odometry.twist.vx, 0.2, 0.01);  // reported in the base frame
  // where the base truly is: the odometry's errors are a percent of the way
  const Eigen::Vector3d truth = find_session(robot)->world().base_pose();
  EXPECT_NEAR(truth[2], M_PI / 2, 0.02);
  EXPECT_NEAR(truth[1], 0.2, 0.01);
  EXPECT_NEAR(truth[0], 0.0, 0.01);
}

TEST(SimBackendTest, ActivationDropsACommandGivenBefore) {
  hal::Robot robot = make_default_robot();
  for (hal::HardwareComponent* c : robot.components()) c->configure();
  const hal::Duration period(0.002);
  robot.read_all(robot.clock->now(), period);
  const Eigen::VectorXd start = robot.arm->joint_state().position;
  Eigen::VectorXd stale = Eigen::VectorXd::Zero(7);
  stale[0] = 0.5;
  ASSERT_EQ(robot.arm->set_velocity_command(stale), hal::ReturnStatus::ok);
  EXPECT_EQ(robot.arm->write(robot.clock->now(), period), hal::ReturnStatus::error);  // inactive: nothing moves
  for (hal::HardwareComponent* c : robot.components()) c->activate();
  hal::Time t = robot.clock->now();
  for (int i = 0; i < 100; ++i) {
    robot.write_all(t, period);
    t += period;
    robot.clock->wait_until(t);
  }
  robot.read_all(t, period);
  EXPECT_LT((robot.arm->joint_state().position - start).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(SimBackendTest, GripperHoldsWhenStopped) {
  hal::Robot robot = make_default_robot();
  robot.start();
  const hal::Duration period(0.002);
  ASSERT_EQ(robot.gripper->set_command({0.09, 0.05, 10.0}), hal::ReturnStatus::ok);
  robot.write_all(robot.clock->now(), period);
  robot.clock->wait_until(robot.clock->now() + hal::Duration(0.2));
  robot.stop();
  robot.clock->wait_until(robot.clock->now() + hal::Duration(0.05));
  robot.read_all(robot.clock->now(), period);
  const double stopped_at = robot.gripper->gripper_state().width;
  robot.clock->wait_until(robot.clock->now() + hal::Duration(1.0));
  robot.read_all(robot.clock->now(), period);
  EXPECT_LT(stopped_at, 0.05);
  EXPECT_NEAR(robot.gripper->gripper_state().width, stopped_at, 1e-3);
}

TEST(SimBackendTest, ClockAdvancesPhysics) {
  hal::Robot robot = make_default_robot();
  robot.start();
  EXPECT_NEAR(robot.clock->now().count(), 0.0, 1e-12);
  robot.clock->wait_until(hal::Time(0.5));
  EXPECT_NEAR(robot.clock->now().count(), 0.5, 1e-9);
  robot.clock->wait_until(hal::Time(0.2));  // the past: returns at once
  EXPECT_NEAR(robot.clock->now().count(), 0.5, 1e-9);
}

TEST(SimBackendTest, GrabsASynchronisedPair) {
  hal::Robot robot = make_default_robot();
  robot.start();
  cv::Mat left, right;
  EXPECT_EQ(robot.camera->retrieve(hal::CameraSide::left, left), hal::ReturnStatus::error);  // nothing grabbed
  ASSERT_EQ(robot.camera->grab(), hal::ReturnStatus::ok);
  ASSERT_EQ(robot.camera->retrieve(hal::CameraSide::left, left), hal::ReturnStatus::ok);
  ASSERT_EQ(robot.camera->retrieve(hal::CameraSide::right, right), hal::ReturnStatus::ok);
  EXPECT_EQ(left.size(), cv::Size(640, 240));
  EXPECT_EQ(right.size(), cv::Size(640, 240));
  EXPECT_GT(cv::norm(left, right, cv::NORM_L1), 0.0);  // two viewpoints, two images
}

TEST(SimBackendTest, AFullReadoutSeesTheSameFieldTwiceAsFinely) {
  hal::Robot robot = make_exact_camera_robot();
  EXPECT_EQ(robot.camera->set_readout(hal::Readout::full), hal::ReturnStatus::error);  // not configured
  robot.start();
  EXPECT_EQ(robot.camera->readout(), hal::Readout::decimated);
  cv::Mat video, still;
  ASSERT_EQ(robot.camera->grab(), hal::ReturnStatus::ok);
  ASSERT_EQ(robot.camera->retrieve(hal::CameraSide::left, video), hal::ReturnStatus::ok);
  ASSERT_EQ(robot.camera->set_readout(hal::Readout::full), hal::ReturnStatus::ok);
  EXPECT_EQ(robot.camera->readout(), hal::Readout::full);
  ASSERT_EQ(robot.camera->grab(), hal::ReturnStatus::ok);
  ASSERT_EQ(robot.camera->retrieve(hal::CameraSide::left, still), hal::ReturnStatus::ok);
  ASSERT_EQ(still.size(), cv::Size(1280, 480));
  const hal::StereoCalibration& full = robot.camera->calibration(hal::Readout::full);
  const hal::CameraIntrinsics& video_k = robot.camera->calibration().left;
  EXPECT_EQ(full.left.width, 1280);
  EXPECT_EQ(full.left.height, 480);
  EXPECT_DOUBLE_EQ(full.left.K(0, 0), 2.0 * video_k.K(0, 0));
  EXPECT_DOUBLE_EQ(full.left.K(0, 2), 639.5);  // the image's middle, as the video frame's 319.5
  EXPECT_DOUBLE_EQ(full.left.K(1, 2), 239.5);
  EXPECT_TRUE(full.ee_T_left.isApprox(robot.camera->calibration().ee_T_left));
  // averaged over each 2x2 block, the still is the video frame; averaged over blocks one
  // still pixel (half a video pixel) off, it is not: the still sees the frame's field, to
  // within less than half a video pixel
  const auto mean_difference = [&](int shift) {
    cv::Mat averaged, difference;
    cv::resize(still(cv::Rect(shift, 0, 1278, 480)), averaged, cv::Size(639, 240), 0.0, 0.0, cv::INTER_AREA);
    cv::absdiff(averaged, video(cv::Rect(0, 0, 639, 240)), difference);
    const cv::Scalar per_channel = cv::mean(difference);
    return per_channel[0] + per_channel[1] + per_channel[2];
  };
  EXPECT_LT(mean_difference(0), 0.5);  // grey levels, summed over B, G, R
  EXPECT_GT(mean_difference(1), 3.0 * mean_difference(0));
  EXPECT_GT(mean_difference(2), 3.0 * mean_difference(0));
  ASSERT_EQ(robot.camera->set_readout(hal::Readout::decimated), hal::ReturnStatus::ok);
  ASSERT_EQ(robot.camera->grab(), hal::ReturnStatus::ok);
  ASSERT_EQ(robot.camera->retrieve(hal::CameraSide::left, still), hal::ReturnStatus::ok);
  EXPECT_EQ(still.size(), cv::Size(640, 240));
  EXPECT_EQ(cv::norm(still, video, cv::NORM_INF), 0.0);  // the video frame as before
}

}  // namespace
}  // namespace librarian::sim

namespace librarian::sim {
namespace {

std::vector<Eigen::Vector3d> wrist_forces(int reads) {
  hal::Robot robot = make_default_robot();
  robot.start();
  std::vector<Eigen::Vector3d> forces;
  for (int i = 0; i < reads; ++i) {
    const hal::Time now = robot.clock->now();
    robot.read_all(now, hal::Duration(0.002));
    forces.push_back(robot.wrist_sensor->wrench().force);
    robot.write_all(now, hal::Duration(0.002));
    robot.clock->wait_until(now + hal::Duration(0.002));
  }
  robot.stop();
  return forces;
}

// the simulated JR3: seeded noise on every read, the same seed the same readings
TEST(SimBackendTest, TheWristSensorIsNoisyAndRepeatable) {
  const std::vector<Eigen::Vector3d> first = wrist_forces(20);
  const std::vector<Eigen::Vector3d> again = wrist_forces(20);
  ASSERT_EQ(first.size(), again.size());
  double spread = 0.0;
  for (std::size_t i = 0; i < first.size(); ++i) {
    EXPECT_EQ(first[i], again[i]);
    spread = std::max(spread, (first[i] - first[0]).norm());
  }
  EXPECT_GT(spread, 0.01);  // the robot holds still: what changes is the noise
  hal::Robot robot = make_default_robot();
  EXPECT_EQ(robot.wrist_sensor->range(), Eigen::Vector2d(200.0, 12.0));
}

// the robot is told the camera with the scene's calibration errors; the truth renders
TEST(SimBackendTest, TheCameraIsToldItsCalibrationWithTheScenesErrors) {
  hal::Robot robot = make_default_robot();
  robot.start();
  const std::shared_ptr<SimSession> session = find_session(robot);
  const hal::StereoCalibration& truth = session->camera_calibration();
  const hal::StereoCalibration& told = robot.camera->calibration();
  const hal::StereoCalibration expected = calibration_with_errors(
      truth, session->options().scene.camera.errors, stream_seed(session->options().seed, streams::kCameraCalibration));
  EXPECT_EQ(told.left.K, expected.left.K);
  EXPECT_TRUE(told.ee_T_right.isApprox(expected.ee_T_right, 0.0));
  EXPECT_NE(told.left.K, truth.left.K);
  EXPECT_FALSE(told.ee_T_left.isApprox(truth.ee_T_left, 1e-9));
  EXPECT_EQ(robot.camera->calibration(hal::Readout::full).left.K(0, 0), 2.0 * told.left.K(0, 0));
}

// a still scene grabbed twice: the noise differs, the same seed repeats it
TEST(SimBackendTest, ImagesAreNoisyAndRepeatable) {
  const auto two_grabs = [](hal::Robot robot) {
    robot.start();
    std::vector<cv::Mat> images(2);
    for (cv::Mat& image : images) {
      EXPECT_EQ(robot.camera->grab(), hal::ReturnStatus::ok);
      EXPECT_EQ(robot.camera->retrieve(hal::CameraSide::left, image), hal::ReturnStatus::ok);
    }
    return images;
  };
  const std::vector<cv::Mat> noisy = two_grabs(make_default_robot());
  const std::vector<cv::Mat> again = two_grabs(make_default_robot());
  const std::vector<cv::Mat> exact = two_grabs(make_exact_camera_robot());
  EXPECT_GT(cv::norm(noisy[0], noisy[1], cv::NORM_L1), 0.0);
  EXPECT_EQ(cv::norm(noisy[0], again[0], cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(noisy[1], again[1], cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(exact[0], exact[1], cv::NORM_INF), 0.0);
  // 1.5 grey levels of noise and half a pixel of blur on the exact image
  cv::Mat signed_difference;
  cv::subtract(noisy[0], exact[0], signed_difference, cv::noArray(), CV_32F);
  cv::Scalar mean, deviation;
  cv::meanStdDev(signed_difference.reshape(1), mean, deviation);
  EXPECT_GT(deviation[0], 1.0);
  EXPECT_LT(deviation[0], 4.0);
}

// the odometry reads where the robot believes it stands, the world has it where it is
TEST(SimBackendTest, TheOdometryReadsThePoseTheRobotBelieves) {
  hal::Robot robot = make_default_robot();
  const std::shared_ptr<SimSession> session = find_session(robot);
  const Eigen::VectorXd arm = session->world().arm_position();
  session->set_start({0.02, -0.01, 0.03}, arm, 0.02, Eigen::Vector3d::Zero());
  robot.start();
  const hal::Pose2d& read = robot.base->odometry().pose;
  EXPECT_NEAR(read.x, 0.0, 1e-9);
  EXPECT_NEAR(read.y, 0.0, 1e-9);
  EXPECT_NEAR(read.yaw, 0.0, 1e-9);
  EXPECT_NEAR(session->world().base_pose()[0], 0.02, 1e-6);
}

}  // namespace
}  // namespace librarian::sim
