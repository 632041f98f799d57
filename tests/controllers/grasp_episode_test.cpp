#include "librarian/controllers/grasp_episode.h"

#include <gtest/gtest.h>

#include <cmath>

#include "librarian/common/error.h"

namespace librarian::controllers {
namespace {

vision::LabelQuad quad(float x, float y, float w, float h) {
  vision::LabelQuad q;
  q.corners = {cv::Point2f(x, y), cv::Point2f(x + w, y), cv::Point2f(x + w, y + h), cv::Point2f(x, y + h)};
  return q;
}

TEST(GraspEpisodeTest, TheFeatureIsTheCentreOfTheLeftEdge) {
  const cv::Point2d e = edge_centre(quad(100, 50, 30, 40));
  EXPECT_DOUBLE_EQ(e.x, 100.0);
  EXPECT_DOUBLE_EQ(e.y, 70.0);
}

TEST(GraspEpisodeTest, FollowsTheNearestLabelOfTheSameSize) {
  const vision::LabelQuad previous = quad(100, 50, 30, 40);
  const std::vector<vision::LabelQuad> labels = {quad(60, 50, 30, 40), quad(104, 52, 30, 41), quad(150, 50, 30, 40)};
  ASSERT_TRUE(follow_label(labels, previous));
  EXPECT_EQ(*follow_label(labels, previous), 1u);
  // too far, or far too small, is not the same label
  EXPECT_FALSE(follow_label({quad(160, 50, 30, 40)}, previous));
  EXPECT_FALSE(follow_label({quad(102, 60, 10, 12)}, previous));
  // nor the neighbour on a narrow book, a label's width (here half its height) away, when the
  // target's own label was not found in this frame
  EXPECT_FALSE(follow_label({quad(120, 50, 20, 40)}, previous));
}

TEST(GraspEpisodeTest, ALabelReadFromNearerIsPredictedSmallerAboutItsEdge) {
  // read 0.300 m away as 55 x 66 px; from 0.377 m its edge's centre must be at (363, 100)
  const vision::LabelQuad read = quad(373, 70, 55, 66);
  const vision::LabelQuad predicted = predict_label(read, {363.0, 100.0}, 0.300 / 0.377);
  EXPECT_NEAR(edge_centre(predicted).x, 363.0, 1e-4);
  EXPECT_NEAR(edge_centre(predicted).y, 100.0, 1e-4);
  EXPECT_NEAR(vision::label_width(predicted), 55.0 * 0.300 / 0.377, 1e-4);
  EXPECT_NEAR(vision::label_height(predicted), 66.0 * 0.300 / 0.377, 1e-4);
  EXPECT_THROW(predict_label(read, {363.0, 100.0}, 0.0), InputError);
}

TEST(GraspEpisodeTest, AtTheApproachsStartTheLabelIsSoughtOnlyNearItsPrediction) {
  // heavy_slippery seed 3: `PN236 .D7 1951`'s label, read 0.300 m away as 54 x 76 px, must
  // have its edge's centre at (363.1, 102.8) from 0.377 m. That view's segmentation cut the
  // touching neighbour's label in the wrong place: its left strip, and a quad that took in its
  // right part 14 px left of the prediction. Within a quarter of the height of the label as
  // read (19 px) that quad passed for the target, and the servo put the nail 21 mm off
  const vision::LabelQuad read = quad(373, 81, 54, 76);
  const cv::Point2d edge(363.1, 102.8);
  const vision::LabelQuad strip = quad(334, 74, 12, 53), joined = quad(349, 74, 56, 52);
  EXPECT_TRUE(follow_label({strip, joined}, predict_label(read, edge, 1.0)));
  const StartTarget missed = find_label_at_start({strip, joined}, read, edge, 0.300, 0.377);
  EXPECT_FALSE(missed.seen);
  // then the servo starts from the prediction: 0.8 as large, about the edge
  EXPECT_NEAR(edge_centre(missed.quad).x, 363.1, 1e-3);
  EXPECT_NEAR(vision::label_height(missed.quad), 76.0 * 0.300 / 0.377, 1e-3);
  EXPECT_NEAR(start_match_bound(missed.quad), 0.1 * 76.0 * 0.300 / 0.377, 1e-4);
  // the label itself, segmented 1.1 px from its prediction, is found
  const StartTarget found = find_label_at_start({strip, joined, quad(364, 76, 42, 53)}, read, edge, 0.300, 0.377);
  EXPECT_TRUE(found.seen);
  EXPECT_EQ(found.quad.corners[0], cv::Point2f(364, 76));
  EXPECT_NEAR(found.miss, 0.9, 0.1);
  EXPECT_THROW(find_label_at_start({}, read, edge, 0.300, 0.0), InputError);
  EXPECT_DOUBLE_EQ(start_match_bound(quad(0, 0, 10, 20)), 4.0);
  EXPECT_THROW(follow_label({joined}, read, -1.0), InputError);
}

TEST(GraspEpisodeTest, ALabelWiderThanItsBookIsNotTheBooksAlone) {
  // a 33.9 mm book seen at 0.377 m by fx 555: its 29.9 mm label is 44 px wide; the 54 px
  // outline that took in part of a neighbour's is 36.7 mm
  const auto seen = [](double pixels) { return pixels / 555.0 * 0.377; };
  EXPECT_FALSE(wider_than_book(seen(44.0), 0.0339, 0.0015));
  EXPECT_FALSE(wider_than_book(seen(51.0), 0.0339, 0.0015));  // the whole spine, and a pixel
  EXPECT_TRUE(wider_than_book(seen(54.0), 0.0339, 0.0015));
}

TEST(GraspEpisodeTest, APixelMeetsThePlaneAndThePlaneMovesWithTheCamera) {
  vision::PlaneEstimate plane;
  plane.valid = true;
  plane.normal = -Eigen::Vector3d::UnitZ();
  plane.distance = 0.5;  // z = 0.5
  Eigen::Matrix3d k;
  k << 500, 0, 320, 0, 500, 120, 0, 0, 1;
  const std::optional<Eigen::Vector3d> p = point_on_plane(plane, k, {420, 120});
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->z(), 0.5, 1e-12);
  EXPECT_NEAR(p->x(), 0.1, 1e-12);
  // the camera 0.2 m nearer: the plane is 0.3 m away
  const Eigen::Isometry3d now_T_then(Eigen::Translation3d(0.0, 0.0, -0.2));
  const vision::PlaneEstimate moved = move_plane(plane, now_T_then);
  EXPECT_NEAR(moved.distance, 0.3, 1e-12);
  // a plane seen edge-on or behind the camera gives no point
  plane.normal = Eigen::Vector3d::UnitX();
  plane.distance = 0.1;
  EXPECT_FALSE(point_on_plane(plane, k, {320, 120}));
}

TEST(GraspEpisodeTest, TheTaskFrameIsLevelAndLooksIntoTheBooks) {
  vision::PlaneEstimate plane;
  plane.valid = true;
  plane.normal = Eigen::Vector3d(0.1, 0.2, -1.0).normalized();  // seen a little from the side and from above
  plane.distance = 0.3;
  // a left camera looking along the base's +x, image x along -y, image y down
  Eigen::Isometry3d base_T_left = Eigen::Isometry3d::Identity();
  base_T_left.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const Eigen::Isometry3d task = books_task_frame(plane, base_T_left, Eigen::Vector3d(1, 2, 3));
  const Eigen::Matrix3d r = task.linear();
  EXPECT_NEAR(r.col(2).z(), 0.0, 1e-12);               // z level
  EXPECT_GT(r.col(2).x(), 0.9);                         // into the books
  EXPECT_NEAR(r.col(1).dot(Eigen::Vector3d::UnitZ()), -1.0, 1e-12);  // y down
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
  EXPECT_EQ(task.translation(), Eigen::Vector3d(1, 2, 3));
}

TEST(GraspEpisodeTest, TheApproachPutsTheLongNailBeforeTheLabel) {
  ApproachGeometry g;
  const Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  const Eigen::Vector3d edge(0.0, 0.0, 0.5);
  const double width = 0.02;
  const Eigen::Isometry3d tcp = approach_pose(axes, edge, width, g);
  // the tool axis pitched down (toward +y) by the geometry's pitch
  EXPECT_NEAR(std::atan2(tcp.linear()(1, 2), tcp.linear()(2, 2)), g.pitch, 1e-12);
  const Eigen::Vector3d tip = tcp.translation() + g.gripper.left_nail_lead * tcp.linear().col(2);
  EXPECT_NEAR(tip.z(), edge.z() - g.start_gap, 1e-12);
  EXPECT_NEAR(tip.y(), edge.y() - g.tip_above_label, 1e-12);
  // the left nail's left face just right of the label's edge
  const double left_face = tip.x() - 0.5 * width - g.gripper.nail_thickness;
  EXPECT_NEAR(left_face, edge.x() + g.nail_inside_label, 1e-12);
}

}  // namespace
}  // namespace librarian::controllers
