#pragma once
// A robot with no simulator behind it, for tests of the task layer (ros2_control's mock
// system): the arm and the base echo their commands into their states, the gripper's jaws go
// where they are told, the wrist sensor feels nothing, the cameras show fixed images and the
// laser, when it has one, sees a round room.

#include <memory>

#include <opencv2/core.hpp>

#include "librarian/hal/robot.h"
#include "librarian/kinematics/arm_model.h"

namespace librarian::testing {

/// What the fake robot's devices show, shared with the test that made it.
struct FakeWorld {
  cv::Mat left = cv::Mat(240, 640, CV_8UC3, cv::Scalar(128, 128, 128));
  cv::Mat right = cv::Mat(240, 640, CV_8UC3, cv::Scalar(128, 128, 128));
  bool camera_fails = false;    ///< grab() returns error
  int grabs = 0;                ///< grab()s so far
  double grab_wall_time = 0.0;  ///< s of wall time a grab takes (a simulator's render)
  hal::Readout readout = hal::Readout::decimated;
  double time = 0.0;                                ///< s, advanced by the clock
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  ///< N, what the wrist sensor reads
  /// m, what each of the fake laser's 5 rays (every 45 degrees from -90) reads, a sweep each
  /// 0.1 s; 0: the robot has no laser. Set before make_fake_robot.
  double laser_range = 0.0;
  int sweeps = 0;  ///< sweeps the laser completed so far
};

/// The librarian's camera calibration for a 640x240 frame (the sim's, rounded), on the tcp.
hal::StereoCalibration fake_calibration();

/// The fake robot over `world`, its arm at `q` (the arm model's joints). Not started.
hal::Robot make_fake_robot(std::shared_ptr<FakeWorld> world, const kinematics::ArmModel& arm, const Eigen::VectorXd& q);

}  // namespace librarian::testing
