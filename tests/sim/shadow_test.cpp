#include "librarian/sim/shadow.h"

#include <gtest/gtest.h>

#include "librarian/common/error.h"
#include "librarian/tasks/grasp_task.h"
#include "support/paths.h"

namespace librarian::sim {
namespace {

std::shared_ptr<SimSession> plain_session() {
  SimBackendOptions options;
  options.scene = testing::plain_scene();
  return std::make_shared<SimSession>(std::move(options));
}

// the robot where the plain scene puts it, still
FollowedState standing(const SimSession& session) {
  FollowedState s;
  s.base = session.world().base_pose();
  s.joints = tasks::grasp_posture();
  s.joint_velocities = Eigen::VectorXd::Zero(7);
  s.gripper_width = 0.03;
  return s;
}

TEST(ShadowTest, TheNailsOnABookAreTheGraspsWorkAndAnythingElseACollision) {
  EXPECT_TRUE(is_grasp_contact("nail_left", "book_12"));
  EXPECT_TRUE(is_grasp_contact("finger_right_plate", "label_3"));
  EXPECT_FALSE(is_grasp_contact("link4_geom", "book_12"));
  EXPECT_FALSE(is_grasp_contact("nail_left", "shelf_0_1_2"));
  EXPECT_FALSE(is_grasp_contact("base_body", "bookcase_0"));
}

// contacts of the robot that are not the grasp's work, at the world's current pose
std::size_t collisions_now(const SimSession& session) {
  std::size_t n = 0;
  for (const auto& [robot, world] : session.world().robot_contacts()) n += is_grasp_contact(robot, world) ? 0 : 1;
  return n;
}

TEST(ShadowTest, AMotionHeadingIntoTheShelvesIsWarnedOfBeforeItGetsThere) {
  const std::shared_ptr<SimSession> session = plain_session();
  FollowedState s = standing(*session);
  // where driving straight ahead first touches the bookcase or its books
  Shadow now(session, 0.0);
  EXPECT_TRUE(now.follow(s).empty());
  const double start = s.base[0];
  while (collisions_now(*session) == 0 && s.base[0] < start + 2.0) {
    s.base[0] += 0.01;
    now.follow(s);
  }
  ASSERT_GT(collisions_now(*session), 0u) << "nothing ahead of the robot in the plain scene";
  const double contact = s.base[0];
  // closing in at 0.6 m/s: 0.5 s ahead is 0.3 m on
  Shadow ahead(session, 0.5);
  s.base_twist = Eigen::Vector3d(0.6, 0.0, 0.0);
  s.base[0] = contact - 0.5;
  EXPECT_TRUE(ahead.follow(s).empty());  // 0.2 m short even half a second on
  s.base[0] = contact - 0.2;
  const std::vector<PredictedCollision> warned = ahead.follow(s);
  ASSERT_FALSE(warned.empty());
  EXPECT_EQ(collisions_now(*session), 0u);  // the warning comes before the contact
  EXPECT_FALSE(is_grasp_contact(warned.front().robot_geom, warned.front().world_geom));
  // each collision is told once while it lasts
  s.base[0] += 0.01;
  EXPECT_TRUE(ahead.follow(s).empty());
  EXPECT_THROW(Shadow(session, 3.0), InputError);
}

TEST(ShadowTest, AFrameIsTheCameraOverAnOutsideView) {
  const std::shared_ptr<SimSession> session = plain_session();
  Shadow shadow(session, 0.2);
  shadow.follow(standing(*session));
  const cv::Mat frame = shadow.frame();
  const hal::StereoCalibration& c = session->camera_calibration();
  EXPECT_EQ(frame.cols, c.left.width);
  EXPECT_EQ(frame.rows, 2 * c.left.height);
  cv::Scalar mean, deviation;
  cv::meanStdDev(frame(cv::Rect(0, c.left.height, frame.cols, c.left.height)), mean, deviation);
  EXPECT_GT(deviation[0], 5.0);  // the outside view shows something
}

}  // namespace
}  // namespace librarian::sim
