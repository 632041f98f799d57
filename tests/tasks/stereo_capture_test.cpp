#include "librarian/tasks/stereo_capture.h"

#include <gtest/gtest.h>

#include <memory>

#include "librarian/common/error.h"
#include "librarian/kinematics/librarian_arm.h"
#include "librarian/tasks/grasp_task.h"
#include "librarian/tasks/robot_session.h"
#include "support/fake_robot.h"

namespace librarian::tasks {
namespace {

TEST(StereoCaptureTest, PairsAtEitherReadOutAndTheVideoReadOutAfter) {
  auto world = std::make_shared<testing::FakeWorld>();
  world->left.at<cv::Vec3b>(10, 20) = cv::Vec3b(1, 2, 3);
  RobotSession session(testing::make_fake_robot(world, kinematics::librarian_arm_model(), grasp_posture()));
  start_robot(session.robot());
  const StereoPair pair = capture_pair(session.robot());
  EXPECT_EQ(pair.left.size(), cv::Size(640, 240));
  EXPECT_EQ(pair.left.at<cv::Vec3b>(10, 20), cv::Vec3b(1, 2, 3));
  const StereoPair full = capture_full_pair(session.robot());
  EXPECT_EQ(full.left.size(), cv::Size(1280, 480));
  EXPECT_EQ(full.right.size(), cv::Size(1280, 480));
  EXPECT_EQ(world->readout, hal::Readout::decimated);
  // a decimated still is the frame itself; a full one is grabbed
  const int grabs = world->grabs;
  EXPECT_EQ(capture_still(session.robot(), hal::Readout::decimated, pair).data, pair.left.data);
  EXPECT_EQ(world->grabs, grabs);
  EXPECT_EQ(capture_still(session.robot(), hal::Readout::full, pair).cols, 1280);
  world->camera_fails = true;
  EXPECT_THROW(capture_pair(session.robot()), RuntimeError);
  EXPECT_THROW(capture_full_pair(session.robot()), RuntimeError);
  EXPECT_EQ(world->readout, hal::Readout::decimated);
}

}  // namespace
}  // namespace librarian::tasks
