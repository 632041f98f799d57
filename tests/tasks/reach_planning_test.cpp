#include "librarian/tasks/reach_planning.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "librarian/common/error.h"
#include "librarian/common/units.h"
#include "librarian/kinematics/librarian_arm.h"

namespace librarian::tasks {
namespace {

using ::testing::HasSubstr;

// the label's edge centre above the floor on each shelf of a UJI bookcase (library::Bookcase's
// defaults: the boards' tops 0.10 m + 0.2714 m a shelf, the label's edge 35 mm above), top first
constexpr double kShelfLabels[] = {1.764, 1.492, 1.221, 0.949, 0.678, 0.406, 0.135};
constexpr double kLabelWidth = 0.02;
constexpr double kBookHeight = 0.24;  // m, the catalog's

// the books' task frame of a base at the origin facing +x, as plan_shelf_stand takes it
Eigen::Matrix3d task_axes() {
  Eigen::Matrix3d axes;
  axes << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return axes;
}

// where a stand puts the label's edge, in the base frame (the planner's own geometry)
Eigen::Vector3d edge_of(const ShelfStand& stand, double label_height) {
  controllers::ApproachGeometry g;
  g.pitch = stand.approach_pitch;
  g.tip_above_label = stand.tip_above_label;
  g.start_gap = stand.start_gap;
  const Eigen::Vector3d tcp = controllers::approach_pose(task_axes(), Eigen::Vector3d::Zero(), 0.01, g).translation();
  return {ReachOptions{}.mount_forward + stand.standoff - tcp.x(), -tcp.y(), label_height};
}

TEST(ReachPlanningTest, TheMiddleShelvesKeepTheLevelViewAndTheUsualStand) {
  const kinematics::ArmModel arm = kinematics::librarian_arm_model();
  for (const int shelf : {2, 3, 4}) {
    const std::optional<ShelfStand> s = plan_shelf_stand(arm, kShelfLabels[shelf], kLabelWidth, kBookHeight);
    ASSERT_TRUE(s) << "shelf " << shelf;
    EXPECT_TRUE(s->with_margin);
    EXPECT_EQ(s->view_tilt, 0.0);
    EXPECT_NEAR(s->approach_pitch, units::radians(30.0), 1e-12);
    EXPECT_NEAR(s->tip_above_label, 0.01, 1e-12);
    EXPECT_NEAR(s->standoff, 0.72, 1e-12) << "shelf " << shelf;
  }
}

TEST(ReachPlanningTest, TheSecondAndSixthShelvesHaveStandsWithTheMargin) {
  const kinematics::ArmModel arm = kinematics::librarian_arm_model();
  for (const int shelf : {1, 5}) {
    const std::optional<ShelfStand> s = plan_shelf_stand(arm, kShelfLabels[shelf], kLabelWidth, kBookHeight);
    ASSERT_TRUE(s) << "shelf " << shelf;
    EXPECT_TRUE(s->with_margin) << "shelf " << shelf;
    // the reading posture puts the camera where the stand's view is
    const Eigen::Vector3d centre = edge_of(*s, kShelfLabels[shelf]) + 0.5 * kLabelWidth * task_axes().col(0);
    const Eigen::Isometry3d meant =
        reading_camera_pose(task_axes(), centre, s->view_tilt, ReachOptions{}.reading_distance);
    const Eigen::Isometry3d got = arm.forward(s->reading, kinematics::frames::kCamera);
    EXPECT_LT((got.translation() - meant.translation()).norm(), 1e-3) << "shelf " << shelf;
    EXPECT_LT(Eigen::AngleAxisd(got.linear().transpose() * meant.linear()).angle(), 0.01) << "shelf " << shelf;
  }
  // the low shelf: the view looks down, the nails go in higher up the spine than the label
  const std::optional<ShelfStand> low = plan_shelf_stand(arm, kShelfLabels[5], kLabelWidth, kBookHeight);
  ASSERT_TRUE(low);
  EXPECT_LT(low->view_tilt, 0.0);
  EXPECT_GT(low->tip_above_label, 0.01);
}

TEST(ReachPlanningTest, HighLabelsAreReachedFromNearer) {
  const kinematics::ArmModel arm = kinematics::librarian_arm_model();
  const std::optional<ShelfStand> s = plan_shelf_stand(arm, 1.66, kLabelWidth, kBookHeight);
  ASSERT_TRUE(s);
  EXPECT_TRUE(s->with_margin);
  EXPECT_EQ(s->view_tilt, 0.0);
  EXPECT_LT(s->standoff, 0.6);
}

TEST(ReachPlanningTest, TheTopShelfIsReachedFromNearTheBooksAndTheBottomOneIsOutOfReach) {
  const kinematics::ArmModel arm = kinematics::librarian_arm_model();
  const ReachOptions o;
  // the top shelf's labels, 1.76 to 1.79 m up: the base near the books, the tool less pitched,
  // and from 1.79 m the reach starts farther from the spines so the label stays in view
  for (const double label : {kShelfLabels[0], 1.79}) {
    const std::optional<ShelfStand> s = plan_shelf_stand(arm, label, kLabelWidth, kBookHeight);
    ASSERT_TRUE(s) << label;
    EXPECT_TRUE(s->with_margin) << label;
    EXPECT_LT(s->standoff, 0.4) << label;
    EXPECT_LE(s->approach_pitch, units::radians(15.0) + 1e-12) << label;
    EXPECT_GE(s->standoff + s->start_gap - o.mount_forward - o.base_radius, o.base_clearance - 1e-9) << label;
    const Eigen::Vector3d edge = edge_of(*s, label);
    const std::optional<ApproachReach> a = plan_approach_reach(arm, task_axes(), edge, 0.01, s->reading, kBookHeight);
    ASSERT_TRUE(a) << label;
    EXPECT_NEAR(a->start_gap, s->start_gap, 1e-12) << label;
  }
  EXPECT_GT(plan_shelf_stand(arm, 1.79, kLabelWidth, kBookHeight)->start_gap, o.start_gaps.front());
  // with the start at the usual gap only, 1.79 m is out of reach: the label leaves the view
  ReachOptions near_start;
  near_start.start_gaps = {o.start_gaps.front()};
  near_start.tip_heights = {0.0};
  near_start.view_tilts = {0.0};
  EXPECT_FALSE(plan_shelf_stand(arm, 1.79, kLabelWidth, kBookHeight, near_start));
  // with level nails the wrist cannot go under about 0.38 m (docs/grasp.md, Reach on every shelf)
  EXPECT_FALSE(plan_shelf_stand(arm, kShelfLabels[6], kLabelWidth, kBookHeight));
}

TEST(ReachPlanningTest, TheBaseKeepsItsClearanceFromTheBooks) {
  const kinematics::ArmModel arm = kinematics::librarian_arm_model();
  ReachOptions o;
  o.base_clearance = 0.2;
  const std::optional<ShelfStand> s = plan_shelf_stand(arm, 1.66, kLabelWidth, kBookHeight, o);
  ASSERT_TRUE(s);
  EXPECT_GE(s->standoff + s->start_gap - o.mount_forward - o.base_radius, o.base_clearance - 1e-9);
  // the default clearance lets the base nearer (0.32 m behind the approach's tcp)
  EXPECT_LT(plan_shelf_stand(arm, 1.66, kLabelWidth, kBookHeight)->standoff, s->standoff);
}

TEST(ReachPlanningTest, TheApproachFromAStandSeesTheLabelAndGoesOutOfReachFartherAway) {
  const kinematics::ArmModel arm = kinematics::librarian_arm_model();
  const std::optional<ShelfStand> s = plan_shelf_stand(arm, kShelfLabels[3], kLabelWidth, kBookHeight);
  ASSERT_TRUE(s);
  const Eigen::Vector3d edge = edge_of(*s, kShelfLabels[3]);
  const std::optional<ApproachReach> a = plan_approach_reach(arm, task_axes(), edge, 0.01, s->reading, kBookHeight);
  ASSERT_TRUE(a);
  EXPECT_NEAR(a->pitch, s->approach_pitch, 1e-12);
  controllers::ApproachGeometry g;
  g.pitch = a->pitch;
  g.tip_above_label = a->tip_above_label;
  g.start_gap = a->start_gap;
  const Eigen::Isometry3d meant = controllers::approach_pose(task_axes(), edge, 0.01, g);
  EXPECT_LT((arm.forward(a->start, kinematics::frames::kTcp).translation() - meant.translation()).norm(), 1e-3);
  const Eigen::Vector3d seen = arm.forward(a->start, kinematics::frames::kLeftOptical).inverse() * edge;
  EXPECT_LE(std::abs(std::atan2(seen.y(), seen.z())), ReachOptions{}.max_label_angle + 1e-9);
  // a label at the top of the view already when the reach starts is too little to follow
  ReachOptions narrow;
  narrow.max_label_angle = units::radians(1.0);
  EXPECT_FALSE(plan_approach_reach(arm, task_axes(), edge, 0.01, s->reading, kBookHeight, narrow));
  // the same label half a metre farther: no pitch reaches it from here
  EXPECT_FALSE(
      plan_approach_reach(arm, task_axes(), edge + Eigen::Vector3d(0.5, 0.0, 0.0), 0.01, s->reading, kBookHeight));
}

TEST(ReachPlanningTest, TheNailsGoInHigherUpOnlyOnBooksTallEnough) {
  const kinematics::ArmModel arm = kinematics::librarian_arm_model();
  const double low = kShelfLabels[5];
  const std::optional<ShelfStand> tall = plan_shelf_stand(arm, low, kLabelWidth, kBookHeight);
  ASSERT_TRUE(tall);
  ASSERT_GT(tall->tip_above_label, 0.01);
  ASSERT_TRUE(tall->with_margin);
  // a book of 12 cm, or one of unknown height, takes the nails only at the label: there, the
  // stand has no margin left for the base's arrival
  for (const std::optional<double> height : {std::optional<double>(0.12), std::optional<double>()}) {
    const std::optional<ShelfStand> s = plan_shelf_stand(arm, low, kLabelWidth, height);
    ASSERT_TRUE(s);
    EXPECT_NEAR(s->tip_above_label, 0.01, 1e-12);
    EXPECT_FALSE(s->with_margin);
  }
}

TEST(ReachPlanningTest, TheApproachTriesTheStandsOwnWayFirst) {
  const ReachOptions o;
  ShelfStand stand;
  stand.start_gap = o.start_gaps.back();
  stand.tip_above_label = 0.05;
  stand.approach_pitch = units::radians(45.0);
  const ReachOptions p = preferring(o, stand);
  EXPECT_EQ(p.start_gaps, (std::vector<double>{o.start_gaps.back(), o.start_gaps.front()}));
  EXPECT_EQ(p.tip_heights, (std::vector<double>{0.05, 0.01, 0.09, 0.0}));
  EXPECT_EQ(p.approach_pitches.size(), o.approach_pitches.size());
  EXPECT_EQ(p.approach_pitches.front(), units::radians(45.0));
  EXPECT_EQ(p.approach_pitches[1], o.approach_pitches.front());
  // the sixth shelf's stand: its approach from the stand itself is the stand's way
  const kinematics::ArmModel arm = kinematics::librarian_arm_model();
  const std::optional<ShelfStand> s = plan_shelf_stand(arm, kShelfLabels[5], kLabelWidth, kBookHeight);
  ASSERT_TRUE(s);
  const std::optional<ApproachReach> a = plan_approach_reach(arm, task_axes(), edge_of(*s, kShelfLabels[5]), 0.01,
                                                             s->reading, kBookHeight, preferring(o, *s));
  ASSERT_TRUE(a);
  EXPECT_NEAR(a->tip_above_label, s->tip_above_label, 1e-12);
  EXPECT_NEAR(a->pitch, s->approach_pitch, 1e-12);
}

TEST(ReachPlanningTest, OptionsOutOfRangeAreNamed) {
  const kinematics::ArmModel arm = kinematics::librarian_arm_model();
  ReachOptions o;
  o.view_tilts = {units::radians(70.0)};
  EXPECT_THAT([&] { plan_shelf_stand(arm, 1.0, kLabelWidth, kBookHeight, o); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("view_tilts")));
  o = {};
  o.standoff = 1.5;
  EXPECT_THAT([&] { check_reach_options(o); }, ::testing::ThrowsMessage<InputError>(HasSubstr("standoff")));
  o = {};
  o.tip_heights = {};
  EXPECT_THAT([&] { check_reach_options(o); }, ::testing::ThrowsMessage<InputError>(HasSubstr("tip_heights")));
  o = {};
  o.start_gaps = {0.05};
  EXPECT_THAT([&] { check_reach_options(o); }, ::testing::ThrowsMessage<InputError>(HasSubstr("start_gaps")));
  o = {};
  o.base_clearance = -0.01;
  EXPECT_THAT([&] { check_reach_options(o); }, ::testing::ThrowsMessage<InputError>(HasSubstr("base_clearance")));
  o = {};
  o.max_label_angle = 0.0;
  EXPECT_THAT([&] { check_reach_options(o); }, ::testing::ThrowsMessage<InputError>(HasSubstr("max_label_angle")));
  EXPECT_THAT([&] { plan_shelf_stand(arm, std::nan(""), kLabelWidth, kBookHeight); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("finite")));
}

}  // namespace
}  // namespace librarian::tasks
