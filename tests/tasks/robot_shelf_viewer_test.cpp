// The viewer's own rules, without a robot: which shelves it reads, and its options' checks.
// Its views, sweeps and closer looks are tested by whole episodes (tests/evaluation).

#include "librarian/tasks/robot_shelf_viewer.h"

#include <gtest/gtest.h>

#include "librarian/common/error.h"
#include "librarian/kinematics/librarian_arm.h"

namespace librarian::tasks {
namespace {

const kinematics::ArmModel& arm() {
  static const kinematics::ArmModel model = kinematics::librarian_arm_model();
  return model;
}

TEST(RobotShelfViewerTest, EveryShelfOfTheUjiBookcaseButTheBottomIsInSight) {
  const RobotShelfViewerOptions options;
  // the UJI bookcase's label heights, bottom to top (4 cm above each board)
  EXPECT_FALSE(labels_in_sight(arm(), 0.14, options));
  for (const double height : {0.41, 0.68, 0.95, 1.22, 1.49, 1.76})
    EXPECT_TRUE(labels_in_sight(arm(), height, options)) << height;
  // the second-lowest is read from above: its stand looks down
  const std::optional<ShelfStand> low = plan_shelf_stand(arm(), 0.41, options.label_width, std::nullopt, options.reach);
  ASSERT_TRUE(low);
  EXPECT_LT(low->view_tilt, 0.0);
  const std::optional<ShelfStand> middle =
      plan_shelf_stand(arm(), 0.95, options.label_width, std::nullopt, options.reach);
  ASSERT_TRUE(middle);
  EXPECT_EQ(middle->view_tilt, 0.0);
  // a viewer told to read nothing below 0.5 m does not read it
  RobotShelfViewerOptions high = options;
  high.min_label_height = 0.5;
  EXPECT_FALSE(labels_in_sight(arm(), 0.41, high));
}

TEST(RobotShelfViewerTest, OptionsOutOfRangeNameTheirField) {
  RobotShelfViewerOptions o;
  o.min_label_height = -0.1;
  try {
    check_robot_shelf_viewer_options(o);
    FAIL() << "a negative height was taken";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("min_label_height"), std::string::npos) << e.what();
  }
  o = {};
  o.sweep_step = 0.0;
  EXPECT_THROW(check_robot_shelf_viewer_options(o), InputError);
  o = {};
  o.travel_posture = Eigen::VectorXd::Zero(6);
  EXPECT_THROW(check_robot_shelf_viewer_options(o), InputError);
}

}  // namespace
}  // namespace librarian::tasks
