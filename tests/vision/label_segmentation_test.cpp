#include "librarian/vision/label_segmentation.h"

#include <algorithm>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "librarian/common/error.h"

namespace librarian::vision {
namespace {

// a shelf of dark spines with white labels carrying four lines of black "text"
cv::Mat shelf_image(const std::vector<cv::RotatedRect>& labels, double gradient = 0.0) {
  cv::Mat image(240, 640, CV_8UC1);
  for (int x = 0; x < image.cols; ++x) {
    const int spine = 50 + (x / 40 % 3) * 25;  // books of three shades
    image.col(x).setTo(spine);
  }
  for (const cv::RotatedRect& r : labels) {
    cv::Point2f p[4];
    r.points(p);
    std::vector<cv::Point> polygon(p, p + 4);
    cv::fillConvexPoly(image, polygon, cv::Scalar(235), cv::LINE_AA);
    for (int line = 0; line < 4; ++line) {
      const cv::Point2f centre = r.center + cv::Point2f(0, (line - 1.5f) * r.size.height / 5);
      cv::line(image, centre - cv::Point2f(r.size.width / 4, 0), centre + cv::Point2f(r.size.width / 4, 0),
               cv::Scalar(20), 2);
    }
  }
  // light falling off to the right
  for (int x = 0; x < image.cols; ++x) image.col(x) *= 1.0 - gradient * x / image.cols;
  return image;
}

double corner_error(const LabelQuad& found, const cv::RotatedRect& truth) {
  cv::Point2f p[4];
  truth.points(p);
  const auto expected = order_corners({p[0], p[1], p[2], p[3]});
  double worst = 0.0;
  for (std::size_t i = 0; i < 4; ++i) worst = std::max(worst, cv::norm(found.corners[i] - expected[i]));
  return worst;
}

TEST(LabelSegmentationTest, FindsLabelsAtKnownPlacesWithTheirCorners) {
  const std::vector<cv::RotatedRect> truth = {
      {{60, 150}, {36, 48}, 0}, {{180, 140}, {30, 46}, 0}, {{330, 155}, {40, 50}, 0}, {{520, 150}, {34, 46}, 0}};
  const auto found = segment_labels(shelf_image(truth));
  ASSERT_EQ(found.size(), truth.size());
  for (std::size_t i = 0; i < truth.size(); ++i) EXPECT_LT(corner_error(found[i], truth[i]), 2.0) << "label " << i;
  // A top-left, B top-right, C bottom-right, D bottom-left
  EXPECT_LT(found[0].corners[0].x, found[0].corners[1].x);
  EXPECT_LT(found[0].corners[0].y, found[0].corners[3].y);
}

TEST(LabelSegmentationTest, AFinerQuadIsTheLabelInTheFinerReadoutsPixels) {
  // a label found in a frame, seen in the same scene read out twice as finely: each corner
  // lands on the middle of the finer pixels its pixel covers
  const std::vector<cv::RotatedRect> truth = {{{200, 140}, {36, 48}, 6}};
  const std::vector<LabelQuad> found = segment_labels(shelf_image(truth));
  ASSERT_EQ(found.size(), 1u);
  const LabelQuad fine = finer_quad(found[0], 2);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_FLOAT_EQ(fine.corners[i].x, 2.0f * found[0].corners[i].x + 0.5f) << i;
    EXPECT_FLOAT_EQ(fine.corners[i].y, 2.0f * found[0].corners[i].y + 0.5f) << i;
  }
  EXPECT_DOUBLE_EQ(fine.area, 4.0 * found[0].area);
  EXPECT_EQ(fine.interval, found[0].interval);
  // pixel (0, 0) of the frame covers finer pixels (0..1, 0..1), centred at (0.5, 0.5)
  LabelQuad origin;
  const LabelQuad moved = finer_quad(origin, 3);
  EXPECT_FLOAT_EQ(moved.corners[0].x, 1.0f);
  EXPECT_FLOAT_EQ(finer_quad(found[0], 1).corners[2].y, found[0].corners[2].y);
  EXPECT_THROW(finer_quad(found[0], 0), InputError);
}

TEST(LabelSegmentationTest, ALabelsSizeAndCentreComeFromItsCorners) {
  LabelQuad label;
  label.corners = {cv::Point2f(10, 20), cv::Point2f(40, 20), cv::Point2f(40, 60), cv::Point2f(10, 60)};
  EXPECT_DOUBLE_EQ(label_width(label), 30.0);
  EXPECT_DOUBLE_EQ(label_height(label), 40.0);
  EXPECT_FLOAT_EQ(label_centre(label).x, 25.0f);
  EXPECT_FLOAT_EQ(label_centre(label).y, 40.0f);
  label.corners[2] = cv::Point2f(48, 64);  // a corner off the rectangle moves the centre by a quarter of its offset
  EXPECT_FLOAT_EQ(label_centre(label).x, 27.0f);
  EXPECT_FLOAT_EQ(label_centre(label).y, 41.0f);
}

TEST(LabelSegmentationTest, TiltedLabelsKeepTheirCornerOrder) {
  const std::vector<cv::RotatedRect> truth = {{{200, 140}, {36, 48}, 6}, {{420, 140}, {36, 48}, -7}};
  const auto found = segment_labels(shelf_image(truth));
  ASSERT_EQ(found.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) EXPECT_LT(corner_error(found[i], truth[i]), 2.5) << "label " << i;
}

TEST(LabelSegmentationTest, LocalThresholdsCopeWithUnevenLight) {
  const std::vector<cv::RotatedRect> truth = {
      {{60, 150}, {36, 48}, 0}, {{320, 150}, {36, 48}, 0}, {{600, 150}, {30, 48}, 0}};
  // the right of the image gets 55 % of the light of its left
  const auto found = segment_labels(shelf_image(truth, 0.45));
  ASSERT_EQ(found.size(), truth.size());
  for (std::size_t i = 0; i < truth.size(); ++i) EXPECT_LT(corner_error(found[i], truth[i]), 2.0);
  // the paper's single global threshold would lose the dark label: with one interval, and no
  // local second pass, it is gone
  SegmentationParameters global;
  global.intervals = 1;
  global.refine_factor = 0.0;
  EXPECT_LT(segment_labels(shelf_image(truth, 0.45), global).size(), truth.size());
}

TEST(LabelSegmentationTest, LabelOnALightSpineIsSeparatedByTheSecondPass) {
  cv::Mat image = shelf_image({{{300, 150}, {36, 48}, 0}, {{120, 150}, {36, 48}, 0}});
  // the book under the first label is almost as light as the label
  cv::Mat spine = image(cv::Rect(270, 0, 60, 240));
  cv::Mat light(spine.size(), CV_8U, cv::Scalar(185));
  cv::Mat paper = spine > 200;
  light.copyTo(spine, ~paper);
  SegmentationParameters one_pass;
  one_pass.refine_factor = 0.0;
  one_pass.local_contrast = 0.0;
  EXPECT_EQ(segment_labels(image, one_pass).size(), 1u);  // the spine swallows the label
  const auto found = segment_labels(image);
  ASSERT_EQ(found.size(), 2u);
  EXPECT_LT(corner_error(found[1], {{300, 150}, {36, 48}, 0}), 2.5);
}

TEST(LabelSegmentationTest, ShapesWithoutTwoPairsOfParallelSidesAreRejected) {
  cv::Mat image = shelf_image({});
  cv::circle(image, {200, 120}, 30, cv::Scalar(235), cv::FILLED);
  std::vector<cv::Point> triangle = {{400, 90}, {460, 90}, {430, 160}};
  cv::fillConvexPoly(image, triangle, cv::Scalar(235));
  EXPECT_TRUE(segment_labels(image).empty());
}

TEST(LabelSegmentationTest, BadImagesAreInputErrors) {
  EXPECT_THROW(segment_labels(cv::Mat()), InputError);
  EXPECT_THROW(segment_labels(cv::Mat(10, 10, CV_32F)), InputError);
  EXPECT_NO_THROW(segment_labels(cv::Mat(20, 20, CV_8UC3, cv::Scalar(0, 0, 0))));
}

TEST(LabelSegmentationTest, TwoLabelsJoinedAcrossTheLineBetweenSpinesAreSplit) {
  // neighbouring labels with a one-pixel dark line between them, which the text closing bridges
  const std::vector<cv::RotatedRect> truth = {{{300, 150}, {36, 48}, 0}, {{337, 150}, {36, 48}, 0}};
  cv::Mat image = shelf_image(truth);
  image.col(318).rowRange(120, 180).setTo(60);
  const auto found = segment_labels(image);
  ASSERT_EQ(found.size(), 2u);
  EXPECT_LT(found[0].corners[1].x, 319.5F);
  EXPECT_GT(found[1].corners[0].x, 317.5F);
  SegmentationParameters no_split;
  no_split.split_fraction = 0.0;
  EXPECT_EQ(segment_labels(image, no_split).size(), 1u);
}

TEST(LabelSegmentationTest, ALabelJoinedToOneTheSideBorderCutsIsFound) {
  // as a sweep brings a label in at the right border (or takes one out at the left), it is
  // joined across the line between spines to its neighbour: the whole one is found, alone
  for (const bool right : {true, false}) {
    const cv::RotatedRect whole =
        right ? cv::RotatedRect({600, 150}, {36, 48}, 0) : cv::RotatedRect({40, 150}, {36, 48}, 0);
    const cv::RotatedRect cut =
        right ? cv::RotatedRect({637, 150}, {36, 48}, 0) : cv::RotatedRect({3, 150}, {36, 48}, 0);
    cv::Mat image = shelf_image({whole, cut});
    image.col(right ? 618 : 21).rowRange(120, 180).setTo(60);
    const auto found = segment_labels(image);
    ASSERT_EQ(found.size(), 1u) << (right ? "right" : "left");
    EXPECT_LT(corner_error(found[0], whole), 2.5) << (right ? "right" : "left");
  }
}

TEST(LabelSegmentationTest, TwoTouchingLabelsWithNoLineBetweenThemAreSplitWhereTheirPaperSteps) {
  // pressed books whose labels fill their spines: the two papers touch at x = 318 with no
  // dark line, and only their grey tells them apart (the right one 8.5 % darker, with two
  // columns of a grey between where the seam is soft)
  const std::vector<cv::RotatedRect> truth = {{{300, 150}, {36, 48}, 0}, {{336, 150}, {36, 48}, 0}};
  cv::Mat image = shelf_image(truth);
  cv::Mat right_paper = image(cv::Rect(318, 120, 40, 60));
  right_paper.setTo(215, right_paper > 200);
  cv::Mat seam = image(cv::Rect(317, 120, 2, 60));
  seam.setTo(225, seam > 200);
  const auto found = segment_labels(image);
  ASSERT_EQ(found.size(), 2u);
  EXPECT_NEAR(found[0].corners[1].x, 317.5F, 1.5F);
  EXPECT_NEAR(found[1].corners[0].x, 318.5F, 1.5F);
  EXPECT_LT(corner_error(found[1], truth[1]), 2.5);
  SegmentationParameters no_step;
  no_step.step_fraction = 0.0;
  EXPECT_EQ(segment_labels(image, no_step).size(), 1u);
}

TEST(LabelSegmentationTest, ASliverOfANeighboursPaperIsCutOffAndTheLabelKept) {
  // a 44 px label touching a ragged corner of its neighbour's (lighter) paper, as a
  // segmentation cut at a text column leaves it: the step cuts the corner off, which is no
  // label, and the label is kept alone, its left edge at the step
  const std::vector<cv::RotatedRect> truth = {{{300, 150}, {44, 48}, 0}};
  cv::Mat image = shelf_image(truth);
  cv::Mat paper = image(cv::Rect(270, 120, 60, 60));
  paper.setTo(215, paper > 200);
  const std::vector<cv::Point> corner = {{266, 126}, {277, 126}, {277, 173}};
  cv::fillConvexPoly(image, corner, cv::Scalar(235));
  const auto found = segment_labels(image);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_NEAR(found[0].corners[0].x, 278.5F, 1.5F);
  EXPECT_NEAR(found[0].corners[1].x, 321.5F, 1.5F);
}

TEST(LabelSegmentationTest, APartOfASplitMayBeSplitAgainWhereItsPaperSteps) {
  // three labels: a dark line between the first two, none between the last two, whose
  // papers differ in grey. The line splits the region, then the step its right part
  const std::vector<cv::RotatedRect> truth = {
      {{300, 150}, {36, 48}, 0}, {{337, 150}, {36, 48}, 0}, {{373, 150}, {36, 48}, 0}};
  cv::Mat image = shelf_image(truth);
  image.col(318).rowRange(120, 180).setTo(60);
  cv::Mat third = image(cv::Rect(355, 120, 40, 60));
  third.setTo(215, third > 200);
  const auto found = segment_labels(image);
  ASSERT_EQ(found.size(), 3u);
  // (the middle one's right side is cut in the middle of the seam's columns)
  for (std::size_t i = 0; i < 3; ++i) EXPECT_LT(corner_error(found[i], truth[i]), 3.5) << "label " << i;
}

TEST(LabelSegmentationTest, ALabelNoWiderThanALabelMayBeIsNotSplitWhereItsPaperSteps) {
  // a shadow's edge across one label: the same step in its paper, but the label is as tall
  // as two thirds of it is wide, so it is one label
  const std::vector<cv::RotatedRect> truth = {{{300, 150}, {36, 48}, 0}};
  cv::Mat image = shelf_image(truth);
  cv::Mat shaded = image(cv::Rect(300, 120, 30, 60));
  shaded.setTo(215, shaded > 200);
  const auto found = segment_labels(image);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_LT(corner_error(found[0], truth[0]), 2.0);
  // (were labels taken to be half as wide as tall at most, it would be cut in two there)
  SegmentationParameters narrow_labels;
  narrow_labels.max_label_aspect = 0.5;
  EXPECT_EQ(segment_labels(image, narrow_labels).size(), 2u);
}

TEST(LabelSegmentationTest, AnAgedGreyLabelIsFoundByTheDarkerPass) {
  const std::vector<cv::RotatedRect> truth = {
      {{100, 150}, {36, 48}, 0}, {{180, 150}, {30, 48}, 0}, {{500, 150}, {36, 48}, 0}};
  cv::Mat image = shelf_image(truth);
  // the middle label's paper has aged to 45 % of the others' brightness (on a dark spine: in
  // a grey image, grey paper beside a spine as bright is one region)
  cv::Mat paper = image(cv::Rect(165, 126, 31, 49));
  cv::Mat white = paper > 200;
  paper.setTo(105, white);
  SegmentationParameters one_pass;
  one_pass.dark_label_factor = 0.0;
  one_pass.local_contrast = 0.0;
  EXPECT_EQ(segment_labels(image, one_pass).size(), 2u);
  const auto found = segment_labels(image);
  ASSERT_EQ(found.size(), 3u);
  EXPECT_LT(corner_error(found[1], truth[1]), 2.5);
}

TEST(LabelSegmentationTest, ALabelUnderBothThresholdsIsFoundAgainstItsOwnSpine) {
  const std::vector<cv::RotatedRect> truth = {
      {{100, 150}, {36, 48}, 0}, {{300, 150}, {30, 48}, 0}, {{500, 150}, {36, 48}, 0}};
  cv::Mat image = shelf_image(truth);
  // the middle label's paper at 30 % of the others' (aged, in a shadow), under both passes'
  // thresholds, on a spine of 40 that shows above and below it
  image(cv::Rect(270, 0, 60, 240)).setTo(40);
  cv::Mat paper = image(cv::Rect(285, 126, 30, 48));
  paper.setTo(70);
  for (int line = 0; line < 4; ++line) cv::line(paper, {8, 8 + 10 * line}, {22, 8 + 10 * line}, cv::Scalar(15), 2);
  SegmentationParameters two_passes;
  two_passes.local_contrast = 0.0;
  EXPECT_EQ(segment_labels(image, two_passes).size(), 2u);
  const auto found = segment_labels(image);
  ASSERT_EQ(found.size(), 3u);
  EXPECT_LT(corner_error(found[1], truth[1]), 2.5);
}

// three labels 48 px tall centred on row `y`, the middle one aged and in shadow (paper at 70
// on a spine of 40): under both passes' thresholds
cv::Mat dim_label_image(float y, std::vector<cv::RotatedRect>& truth) {
  truth = {{{100, y}, {36, 48}, 0}, {{300, y}, {30, 48}, 0}, {{500, y}, {36, 48}, 0}};
  cv::Mat image = shelf_image(truth);
  image(cv::Rect(270, 0, 60, 240)).setTo(40);
  cv::Mat paper = image(cv::Rect(285, static_cast<int>(y) - 24, 30, 48));
  paper.setTo(70);
  for (int line = 0; line < 4; ++line) cv::line(paper, {8, 8 + 10 * line}, {22, 8 + 10 * line}, cv::Scalar(15), 2);
  return image;
}

TEST(LabelSegmentationTest, TheThirdPassAddsLabelsAndKeepsTheOthersAsFound) {
  std::vector<cv::RotatedRect> truth;
  const cv::Mat image = dim_label_image(150, truth);
  SegmentationParameters two_passes;
  two_passes.local_contrast = 0.0;
  const auto before = segment_labels(image, two_passes);
  const auto after = segment_labels(image);
  ASSERT_EQ(before.size(), 2u);
  ASSERT_EQ(after.size(), 3u);
  for (const LabelQuad& label : before) {
    const bool kept =
        std::any_of(after.begin(), after.end(), [&](const LabelQuad& other) { return other.corners == label.corners; });
    EXPECT_TRUE(kept) << "the label at x " << label.corners[0].x << " changed";
  }
}

TEST(LabelSegmentationTest, TheThirdPassNeedsTheSpineInViewAboveAndBelowTheLabels) {
  // the same labels at the image's bottom: below them no spine is in view to compare with
  std::vector<cv::RotatedRect> truth;
  EXPECT_EQ(segment_labels(dim_label_image(210, truth)).size(), 2u);
  EXPECT_EQ(segment_labels(dim_label_image(30, truth)).size(), 2u);
  const auto found = segment_labels(dim_label_image(120, truth));
  ASSERT_EQ(found.size(), 3u);
  EXPECT_LT(corner_error(found[1], truth[1]), 2.5);
}

// a grey label (x 282-317, y 126-173) on a coloured spine (x 260-339), between two white
// labels on the dark background, whose thresholds the grey one is under
cv::Mat grey_label_between_white_ones(const cv::Scalar& spine, const cv::Scalar& label) {
  cv::Mat image(240, 640, CV_8UC3, cv::Scalar(40, 50, 60));
  image.colRange(260, 340).setTo(spine);
  cv::rectangle(image, cv::Rect(282, 126, 36, 48), label, cv::FILLED);
  cv::rectangle(image, cv::Rect(82, 126, 36, 48), cv::Scalar(235, 235, 235), cv::FILLED);
  cv::rectangle(image, cv::Rect(482, 126, 36, 48), cv::Scalar(235, 235, 235), cv::FILLED);
  return image;
}

TEST(LabelSegmentationTest, GreyPaperUnderBothThresholdsOnAColouredSpineIsFoundByItsColour) {
  // a grey label (80) on a green spine as bright, both darker than either threshold
  // that the white labels set, so that only the colour tells them apart
  const cv::Mat image = grey_label_between_white_ones(cv::Scalar(30, 105, 50), cv::Scalar(79, 80, 81));
  SegmentationParameters two_passes;
  two_passes.local_contrast = 0.0;
  EXPECT_EQ(segment_labels(image, two_passes).size(), 2u);
  const auto found = segment_labels(image);
  ASSERT_EQ(found.size(), 3u);
  EXPECT_NEAR(found[1].corners[0].x, 282.0F, 1.5F);
  EXPECT_NEAR(found[1].corners[2].x, 317.0F, 1.5F);
  EXPECT_NEAR(found[1].corners[0].y, 126.0F, 1.5F);
  EXPECT_NEAR(found[1].corners[2].y, 173.0F, 1.5F);
}

TEST(LabelSegmentationTest, GreyPaperOnASpineAsBrightIsToldApartByItsColour) {
  // a grey label (110) on a brown spine of about the same brightness
  const cv::Mat image = grey_label_between_white_ones(cv::Scalar(60, 105, 150), cv::Scalar(110, 112, 114));
  SegmentationParameters grey_only;
  grey_only.saturation_limit = 0.0;
  EXPECT_EQ(segment_labels(image, grey_only).size(), 2u);
  const auto found = segment_labels(image);
  ASSERT_EQ(found.size(), 3u);
  EXPECT_NEAR(found[1].corners[0].x, 282.0F, 1.5F);
  EXPECT_NEAR(found[1].corners[2].x, 317.0F, 1.5F);
}

TEST(LabelSegmentationTest, NarrowStripsAreNoLabels) {
  cv::Mat image = shelf_image({});
  cv::rectangle(image, cv::Rect(300, 100, 5, 60), cv::Scalar(235), cv::FILLED);
  EXPECT_TRUE(segment_labels(image).empty());
}

}  // namespace
}  // namespace librarian::vision
