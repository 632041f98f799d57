#include "librarian/controllers/grasp_episode.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "librarian/common/error.h"
#include "librarian/common/units.h"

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
  EXPECT_NEAR(r.col(2).z(), 0.0, 1e-12);                             // z level
  EXPECT_GT(r.col(2).x(), 0.9);                                      // into the books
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

// a camera square to the books, 0.3 m before them: its frame is the task frame
vision::PlaneEstimate books_ahead(double distance) {
  vision::PlaneEstimate plane;
  plane.valid = true;
  plane.normal = -Eigen::Vector3d::UnitZ();
  plane.distance = distance;
  return plane;
}

Eigen::Matrix3d intrinsics() {
  Eigen::Matrix3d k;
  k << 555, 0, 320, 0, 555, 120, 0, 0, 1;
  return k;
}

// rotation about the task's z that turns x toward y (a book leaning right by `angle`)
Eigen::Matrix3d turned(double angle) { return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

TEST(GraspEpisodeTest, TheLeanIsTheLabelEdgesDirectionOnTheBooksPlane) {
  const Eigen::Matrix3d k = intrinsics();
  // a label leaning right by 6 degrees: its top corner A right of its bottom corner D
  const double lean = units::radians(6.0);
  vision::LabelQuad label = quad(300, 60, 40, 60);
  label.corners[0] = cv::Point2f(300.0f + static_cast<float>(60.0 * std::tan(lean)), 60.0f);
  const std::optional<double> upright_camera = label_lean(label, books_ahead(0.3), k, Eigen::Matrix3d::Identity());
  ASSERT_TRUE(upright_camera);
  EXPECT_NEAR(*upright_camera, lean, 1e-6);
  // seen from a camera rolled by 4 degrees with the tool, the image slants by 4 less, and the
  // lean on the plane, in the task frame, is the same
  const double roll = units::radians(4.0);
  vision::LabelQuad seen = label;
  const cv::Mat camera_from_level = cv::getRotationMatrix2D(cv::Point2f(320, 120), units::degrees(roll), 1.0);
  for (cv::Point2f& c : seen.corners) {
    std::vector<cv::Point2f> one{c};
    cv::transform(one, one, camera_from_level);
    c = one[0];
  }
  const std::optional<double> rolled_camera = label_lean(seen, books_ahead(0.3), k, turned(roll));
  ASSERT_TRUE(rolled_camera);
  EXPECT_NEAR(*rolled_camera, lean, 1e-4);
  // no plane ahead (it is behind the camera), no lean
  vision::PlaneEstimate behind = books_ahead(0.3);
  behind.normal = Eigen::Vector3d::UnitZ();
  EXPECT_FALSE(label_lean(label, behind, k, Eigen::Matrix3d::Identity()));
}

TEST(GraspEpisodeTest, RollAndPitchAreMeasuredApartWhateverTheOther) {
  const double pitch = units::radians(30.0), roll = units::radians(-7.0);
  // the approach's pitch about the tool's x, then the roll about the task's z
  const Eigen::Matrix3d pitched = Eigen::AngleAxisd(-pitch, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_NEAR(tool_pitch(pitched), pitch, 1e-12);
  EXPECT_NEAR(tool_roll(pitched), 0.0, 1e-12);
  const Eigen::Matrix3d both = turned(roll) * pitched;
  EXPECT_NEAR(tool_roll(both), roll, 1e-12);
  EXPECT_NEAR(tool_pitch(both), pitch, 1e-12);
  // a camera rolled with the tool sees the books' horizontal turned the other way
  EXPECT_NEAR(image_roll(turned(roll)), -roll, 1e-12);
}

TEST(GraspEpisodeTest, ARolledCamerasLabelsAreFoundInALevelledImage) {
  // a row of six light labels on dark spines, level, then the view rolled 8 degrees: the
  // segmentation's bands cross the slanted row, the levelled image's do not
  cv::Mat level(240, 640, CV_8UC3, cv::Scalar(60, 40, 30));
  for (int i = 0; i < 6; ++i) {
    const int x = 30 + 100 * i;
    cv::rectangle(level, cv::Rect(x - 10, 0, 80, 240), cv::Scalar(40 + 20 * i, 80, 120 - 10 * i), cv::FILLED);
    cv::rectangle(level, cv::Rect(x, 90, 50, 60), cv::Scalar(225, 225, 225), cv::FILLED);
    cv::putText(level, "QA", cv::Point(x + 10, 115), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(20, 20, 20), 1);
  }
  const Eigen::Matrix3d k = intrinsics();
  const double roll = units::radians(8.0);
  // the camera turned by -roll on the screen shows the books' horizontal running down to the right
  const cv::Mat camera_from_level = cv::getRotationMatrix2D(cv::Point2f(320, 120), units::degrees(-roll), 1.0);
  cv::Mat rolled;
  cv::warpAffine(level, rolled, camera_from_level, level.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  const std::vector<vision::LabelQuad> found = segment_level_labels(rolled, roll, k);
  ASSERT_EQ(found.size(), 6u);
  for (int i = 0; i < 6; ++i) {
    std::vector<cv::Point2f> a{cv::Point2f(30.0f + 100.0f * i, 90.0f)};
    cv::transform(a, a, camera_from_level);
    double nearest = 1e9;
    for (const vision::LabelQuad& q : found)
      nearest = std::min(nearest, static_cast<double>(std::hypot(q.corners[0].x - a[0].x, q.corners[0].y - a[0].y)));
    EXPECT_LT(nearest, 2.5) << "label " << i << "'s corner A, in the rolled frame's pixels";
  }
  // level within a third of a degree: the frame as it is
  EXPECT_EQ(segment_level_labels(level, 0.004, k).size(), vision::segment_labels(level).size());
}

TEST(GraspEpisodeTest, TheApproachsDriftIsTheServosSpeedPerForwardSpeedButNotWhileTheToolTurns) {
  ApproachDrift drift;
  // a steady 1 mm/s sideways at 10 cm/s toward the books: 0.01 per forward, within 0.1 s
  // (50 cycles of 0.02) to 1/e, and within 1% after 5 time constants
  for (int cycle = 0; cycle < 250; ++cycle) drift.observe(0.001, 0.1, false);
  EXPECT_NEAR(drift.per_forward(), 0.01, 1e-4);
  // while the tool turns to a lean the servo corrects the turn's swing: nothing is taken
  for (int cycle = 0; cycle < 250; ++cycle) drift.observe(0.02, 0.1, true);
  EXPECT_NEAR(drift.per_forward(), 0.01, 1e-4);
  // nor from cycles hardly moving toward the books, nor from samples that are not finite
  const double before = drift.per_forward();
  drift.observe(0.02, ApproachDrift::kMinForwardSpeed, false);
  drift.observe(0.02, -0.1, false);
  drift.observe(std::nan(""), 0.1, false);
  drift.observe(0.02, std::numeric_limits<double>::infinity(), false);
  EXPECT_EQ(drift.per_forward(), before);
  // one sample moves it by the smoothing's share
  drift.observe(0.003, 0.1, false);
  EXPECT_NEAR(drift.per_forward(), before + 0.02 * (0.03 - before), 1e-12);
}

}  // namespace
}  // namespace librarian::controllers
