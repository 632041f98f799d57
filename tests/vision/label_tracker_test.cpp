#include "librarian/vision/label_tracker.h"

#include <gtest/gtest.h>

#include <set>

namespace librarian::vision {
namespace {

const cv::Size kImage(640, 240);

LabelQuad box(float x, float y, float w = 40.0F, float h = 70.0F) {
  return LabelQuad{
      {cv::Point2f(x, y), cv::Point2f(x + w, y), cv::Point2f(x + w, y + h), cv::Point2f(x, y + h)}, w * h, 0};
}

// labels at `xs`, shifted by `shift` pixels
std::vector<LabelQuad> shelf(const std::vector<float>& xs, float shift, float y = 60.0F) {
  std::vector<LabelQuad> labels;
  for (float x : xs) labels.push_back(box(x + shift, y));
  return labels;
}

TEST(LabelTrackerTest, MetricAndFlowAreTheMeanCornerDistanceAndDisplacement) {
  const LabelQuad a = box(100, 50), b = box(103, 54);
  EXPECT_FLOAT_EQ(static_cast<float>(label_distance(a, b)), 5.0F);
  const cv::Point2f f = label_flow(b, a);
  EXPECT_FLOAT_EQ(f.x, 3.0F);
  EXPECT_FLOAT_EQ(f.y, 4.0F);
}

TEST(LabelTrackerTest, MovingLabelsKeepTheirIdsAndTheFlowIsEstimated) {
  LabelTracker tracker;
  const std::vector<float> xs = {100, 200, 300, 400};
  std::vector<int> first_ids;
  for (int frame = 0; frame < 30; ++frame) {
    const auto& tracks = tracker.update(shelf(xs, -3.0F * frame), kImage);
    ASSERT_EQ(tracks.size(), xs.size()) << "frame " << frame;
    std::vector<int> ids;
    for (const Track& t : tracks) ids.push_back(t.id);
    if (frame == 0) first_ids = ids;
    EXPECT_EQ(ids, first_ids) << "frame " << frame;
  }
  EXPECT_NEAR(tracker.flow().x, -3.0F, 1e-4);
  EXPECT_NEAR(tracker.flow().y, 0.0F, 1e-4);
}

TEST(LabelTrackerTest, ALabelLostInTheMiddleIsPredictedByTheFlowAndKeepsItsId) {
  LabelTracker tracker;
  for (int frame = 0; frame < 10; ++frame) tracker.update(shelf({100, 300, 500}, -2.0F * frame), kImage);
  const int middle_id = tracker.tracks()[1].id;
  // the middle label is not segmented for three frames
  for (int frame = 10; frame < 13; ++frame) {
    const auto& tracks = tracker.update(shelf({100, 500}, -2.0F * frame), kImage);
    ASSERT_EQ(tracks.size(), 3u);
    EXPECT_EQ(tracks[1].id, middle_id);
    EXPECT_EQ(tracks[1].state, TrackState::predicted);
    EXPECT_NEAR(tracks[1].label.corners[0].x, 300.0F - 2.0F * frame, 1e-3);
  }
  const auto& back = tracker.update(shelf({100, 300, 500}, -26.0F), kImage);
  EXPECT_EQ(back[1].id, middle_id);
  EXPECT_EQ(back[1].state, TrackState::measured);
}

TEST(LabelTrackerTest, LabelsLeaveThroughTheSideOnly) {
  LabelTracker tracker;
  // moving left, the first label leaves the image; new ones appear on the right
  std::set<int> ids;
  for (int frame = 0; frame < 40; ++frame) {
    std::vector<LabelQuad> labels;
    for (float x : {30.0F, 300.0F}) {
      const LabelQuad label = box(x - 3.0F * frame, 60);
      if (label.corners[0].x > 1.0F) labels.push_back(label);  // cut by the border: not segmented
    }
    for (const Track& t : tracker.update(labels, kImage)) ids.insert(t.id);
  }
  EXPECT_EQ(ids.size(), 2u);
  ASSERT_EQ(tracker.tracks().size(), 1u);  // the first has gone
}

TEST(LabelTrackerTest, AnImprobableSizeIsRepairedFromTheGoodLabel) {
  LabelTracker tracker;
  for (int frame = 0; frame < 6; ++frame) tracker.update({box(200.0F - frame, 60)}, kImage);
  // a bad segmentation: the label merged with the spine below it
  const auto& tracks = tracker.update({box(194, 60, 40, 140)}, kImage);
  ASSERT_EQ(tracks.size(), 1u);
  EXPECT_EQ(tracks[0].state, TrackState::repaired);
  EXPECT_NEAR(tracks[0].label.corners[3].y - tracks[0].label.corners[0].y, 70.0F, 1e-3);
  EXPECT_NEAR(tracks[0].label.corners[0].x, 194.0F, 1e-3);  // the good label moved by the flow
}

TEST(LabelTrackerTest, TwoLabelsMergedIntoOneMakeNoNewTrack) {
  LabelTracker tracker;
  for (int frame = 0; frame < 5; ++frame) tracker.update(shelf({200, 241}, 0.0F), kImage);
  const auto& tracks = tracker.update({box(200, 60, 81, 70)}, kImage);
  ASSERT_EQ(tracks.size(), 2u);
  EXPECT_EQ(tracks[0].id, 1);
  EXPECT_EQ(tracks[1].id, 2);
}

TEST(LabelTrackerTest, AKnownFlowReplacesTheEstimate) {
  LabelTracker tracker;
  tracker.update(shelf({100, 300}, 0.0F), kImage);
  // a jump of 25 px a frame is beyond the gate unless the motion is known
  const auto& tracks = tracker.update(shelf({100, 300}, -25.0F), kImage, cv::Point2f(-25.0F, 0.0F));
  ASSERT_EQ(tracks.size(), 2u);
  EXPECT_EQ(tracks[0].id, 1);
  EXPECT_EQ(tracks[1].id, 2);
  EXPECT_FLOAT_EQ(tracker.flow().x, -25.0F);
}

}  // namespace
}  // namespace librarian::vision
