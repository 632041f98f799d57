#include "librarian/vision/spine_measurement.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

#include "librarian/common/error.h"

namespace librarian::vision {
namespace {

// one spine of a synthetic shelf: its columns [left, right) at the label's row, its colour,
// and a dark seam of `seam` px at its right
struct Spine {
  double left = 0.0;
  double right = 0.0;
  cv::Scalar colour;
  int seam = 0;
};

constexpr int kLabelTop = 110, kLabelBottom = 160;

// spines with a fine vertical grain (each column a little lighter or darker, seeded), leaning
// by `slope` px per row about the label's top row, and a white label on spine `target`
cv::Mat shelf(const std::vector<Spine>& spines, std::size_t target, double label_left, double label_right,
              double slope = 0.0, std::uint32_t seed = 1) {
  cv::Mat image(240, 640, CV_8UC3, cv::Scalar(40, 50, 60));
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> grain(-12.0, 12.0);
  std::vector<double> column_grain(640);
  for (double& g : column_grain) g = grain(random);
  for (int y = 0; y < image.rows; ++y) {
    const double shift = (y - kLabelTop) * slope;
    for (int x = 0; x < image.cols; ++x) {
      const double at = x - shift;  // where this pixel is on the label's row
      for (const Spine& s : spines) {
        if (at < s.left || at >= s.right + s.seam) continue;
        const bool in_seam = at >= s.right;
        const auto g = column_grain[static_cast<std::size_t>(std::clamp(static_cast<int>(at), 0, 639))];
        for (int k = 0; k < 3; ++k) {
          const double v = in_seam ? 15.0 : s.colour[k] + g;
          image.at<cv::Vec3b>(y, x)[k] = cv::saturate_cast<unsigned char>(v);
        }
      }
    }
  }
  (void)target;
  const double bottom_shift = (kLabelBottom - kLabelTop) * slope;
  const std::vector<cv::Point> label{{static_cast<int>(label_left), kLabelTop},
                                     {static_cast<int>(label_right), kLabelTop},
                                     {static_cast<int>(label_right + bottom_shift), kLabelBottom},
                                     {static_cast<int>(label_left + bottom_shift), kLabelBottom}};
  cv::fillConvexPoly(image, label, cv::Scalar(235, 235, 235));
  return image;
}

LabelQuad quad(double left, double right, double slope = 0.0) {
  const double shift = (kLabelBottom - kLabelTop) * slope;
  LabelQuad q;
  q.corners = {cv::Point2f(static_cast<float>(left), kLabelTop), cv::Point2f(static_cast<float>(right), kLabelTop),
               cv::Point2f(static_cast<float>(right + shift), kLabelBottom),
               cv::Point2f(static_cast<float>(left + shift), kLabelBottom)};
  return q;
}

TEST(SpineMeasurementTest, FindsBothSidesOfASpineBetweenSeams) {
  const std::vector<Spine> spines{{200.0, 280.0, cv::Scalar(60, 120, 70), 2},
                                  {282.0, 330.0, cv::Scalar(80, 90, 150), 2},
                                  {332.0, 420.0, cv::Scalar(140, 100, 60), 2}};
  const cv::Mat image = shelf(spines, 1, 290.0, 322.0);
  const SpineSides sides = measure_spine(image, quad(290.0, 322.0));
  ASSERT_TRUE(sides.left && sides.right);
  // the spine takes columns 282..329: its sides are half a pixel outside them
  EXPECT_NEAR(*sides.left, 281.5, 0.75);
  EXPECT_NEAR(*sides.right, 329.5, 0.75);
  EXPECT_NEAR(*sides.width(), 48.0, 1.0);
}

TEST(SpineMeasurementTest, FindsASideAgainstAFlushNeighbourOfAnotherColour) {
  // no seam: the neighbours are pressed against the spine
  const std::vector<Spine> spines{{200.0, 282.0, cv::Scalar(70, 110, 60), 0},
                                  {282.0, 330.0, cv::Scalar(70, 80, 120), 0},
                                  {330.0, 420.0, cv::Scalar(110, 80, 70), 0}};
  const SpineSides sides = measure_spine(shelf(spines, 1, 292.0, 320.0), quad(292.0, 320.0));
  ASSERT_TRUE(sides.left && sides.right);
  EXPECT_NEAR(*sides.left, 281.5, 1.0);
  EXPECT_NEAR(*sides.right, 329.5, 1.0);
}

TEST(SpineMeasurementTest, FollowsALeaningSpine) {
  const double slope = 0.3;  // px of x per row: about 17 degrees
  const std::vector<Spine> spines{{200.0, 280.0, cv::Scalar(60, 120, 70), 3},
                                  {283.0, 340.0, cv::Scalar(80, 90, 150), 3},
                                  {343.0, 420.0, cv::Scalar(140, 100, 60), 3}};
  const SpineSides sides = measure_spine(shelf(spines, 1, 295.0, 328.0, slope), quad(295.0, 328.0, slope));
  ASSERT_TRUE(sides.left && sides.right);
  EXPECT_NEAR(sides.row, kLabelTop, 1e-9);
  EXPECT_NEAR(*sides.left, 282.5, 1.0);
  EXPECT_NEAR(*sides.right, 339.5, 1.0);
}

TEST(SpineMeasurementTest, UsesTheSpineBelowTheLabelWhenTheImageEndsAboveIt) {
  const std::vector<Spine> spines{{200.0, 280.0, cv::Scalar(60, 120, 70), 2},
                                  {282.0, 330.0, cv::Scalar(80, 90, 150), 2},
                                  {332.0, 420.0, cv::Scalar(140, 100, 60), 2}};
  const cv::Mat image = shelf(spines, 1, 290.0, 322.0);
  // the same shelf cropped just above the label
  const cv::Mat cropped = image.rowRange(kLabelTop - 2, image.rows).clone();
  LabelQuad label = quad(290.0, 322.0);
  for (cv::Point2f& c : label.corners) c.y -= static_cast<float>(kLabelTop - 2);
  const SpineSides sides = measure_spine(cropped, label);
  ASSERT_TRUE(sides.left && sides.right);
  EXPECT_NEAR(*sides.width(), 48.0, 1.0);
}

TEST(SpineMeasurementTest, LeavesASideOutOfReachOrPastTheImageUnknown) {
  const std::vector<Spine> spines{{100.0, 282.0, cv::Scalar(60, 120, 70), 2},
                                  {282.0, 640.0, cv::Scalar(80, 90, 150), 0}};
  const cv::Mat image = shelf(spines, 1, 300.0, 340.0);
  SpineParameters parameters;
  parameters.reach = 60.0;
  const SpineSides sides = measure_spine(image, quad(300.0, 340.0), parameters);
  ASSERT_TRUE(sides.left);
  EXPECT_NEAR(*sides.left, 281.5, 0.75);
  EXPECT_FALSE(sides.right);  // the spine goes on past the reach
  EXPECT_TRUE(sides.right_past_reach);
  EXPECT_FALSE(sides.left_past_reach);
  EXPECT_FALSE(sides.width());
  // a label at the image's edge: the spine's side would be past it
  const SpineSides at_edge = measure_spine(image, quad(600.0, 636.0), parameters);
  EXPECT_FALSE(at_edge.right);
  EXPECT_FALSE(at_edge.right_past_reach);
}

TEST(SpineMeasurementTest, ASidePastANeighboursLabelIsTheNeighboursAndIsDropped) {
  // the target's right neighbour has the target's colour and no seam between them: the
  // side found is the neighbour's far one, past the neighbour's own label
  const std::vector<Spine> spines{{200.0, 282.0, cv::Scalar(70, 110, 60), 2},
                                  {284.0, 330.0, cv::Scalar(70, 80, 120), 0},
                                  {330.0, 400.0, cv::Scalar(70, 80, 120), 2},
                                  {402.0, 480.0, cv::Scalar(140, 100, 60), 2}};
  cv::Mat image = shelf(spines, 1, 292.0, 320.0);
  const std::vector<cv::Point> neighbour_label{
      {345, kLabelTop}, {385, kLabelTop}, {385, kLabelBottom}, {345, kLabelBottom}};
  cv::fillConvexPoly(image, neighbour_label, cv::Scalar(235, 235, 235));
  const std::vector<LabelQuad> labels{quad(292.0, 320.0), quad(345.0, 385.0)};
  const SpineSides seen = measure_spine(image, labels[0]);
  ASSERT_TRUE(seen.right);
  ASSERT_GT(*seen.right, 390.0);  // the two spines read as one
  const SpineSides kept = without_sides_past_labels(seen, labels, 0, SpineParameters{}.reach);
  EXPECT_FALSE(kept.right);
  ASSERT_TRUE(kept.left);
  EXPECT_DOUBLE_EQ(*kept.left, *seen.left);
  // a side short of the neighbour's label stays
  const SpineSides near = without_sides_past_labels(seen, {quad(292.0, 320.0), quad(420.0, 450.0)}, 0, 80.0);
  EXPECT_EQ(near.right, seen.right);
  // labels of another row do not count
  LabelQuad lower = quad(345.0, 385.0);
  for (cv::Point2f& c : lower.corners) c.y += 100.0f;
  EXPECT_EQ(without_sides_past_labels(seen, {labels[0], lower}, 0, 80.0).right, seen.right);
  EXPECT_THROW(without_sides_past_labels(seen, labels, 2, 80.0), InputError);
}

TEST(SpineMeasurementTest, ASpineGoingOnPastTheReachIsNotWhereANeighboursLabelBeginsWithin) {
  SpineSides sides;
  sides.left = 280.0;
  sides.right_past_reach = true;
  const std::vector<LabelQuad> labels{quad(292.0, 320.0), quad(360.0, 390.0)};
  EXPECT_FALSE(without_sides_past_labels(sides, labels, 0, 80.0).right_past_reach);
  // a label beyond the reach leaves the spine as wide as seen
  EXPECT_TRUE(without_sides_past_labels(sides, labels, 0, 30.0).right_past_reach);
}

TEST(SpineMeasurementTest, RefusesBadInput) {
  const LabelQuad label = quad(290.0, 322.0);
  EXPECT_THROW(measure_spine(cv::Mat(), label), InputError);
  EXPECT_THROW(measure_spine(cv::Mat(240, 640, CV_32FC1, cv::Scalar(0.0)), label), InputError);
  SpineParameters bad;
  bad.contrast = 0.0;
  EXPECT_THROW(measure_spine(cv::Mat(240, 640, CV_8UC3, cv::Scalar(0, 0, 0)), label, bad), InputError);
}

}  // namespace
}  // namespace librarian::vision
