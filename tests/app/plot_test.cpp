#include "librarian/app/plot.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "librarian/common/atomic_file.h"
#include "librarian/common/error.h"
#include "support/input_error.h"
#include "support/paths.h"

namespace librarian::app {
namespace {

using ::testing::HasSubstr;

const cv::Scalar kRed(0, 0, 255);
const cv::Scalar kBlue(255, 0, 0);

PlotOptions force_options() {
  PlotOptions options;
  options.title = "Grasp force";
  options.x_label = "time (s)";
  options.y_label = "force (N)";
  options.horizontal_lines = {{5.0, "target"}};
  options.vertical_lines = {{1.0, "contact"}};
  return options;
}

PlotSeries ramp(const std::string& name, const cv::Scalar& colour) {
  PlotSeries series{name, {}, {}, colour};
  for (int i = 0; i <= 100; ++i) {
    series.x.push_back(i * 0.02);
    series.y.push_back(i < 50 ? 0.0 : (i - 50) * 0.12);
  }
  return series;
}

/// Pixels of exactly `colour` inside `area`.
int count_colour(const cv::Mat& image, const cv::Scalar& colour, cv::Rect area = {}) {
  if (area.area() == 0) area = cv::Rect(0, 0, image.cols, image.rows);
  cv::Mat mask;
  const cv::Scalar exact(colour[0], colour[1], colour[2]);
  cv::inRange(image(area), exact, exact, mask);
  return cv::countNonZero(mask);
}

/// Options with a log y axis (designated initializers would trip -Wmissing-field-initializers).
PlotOptions log_options() {
  PlotOptions options;
  options.log_y = true;
  return options;
}

using testing::input_error_of;

TEST(PlotTest, WritesAPngOfTheRequestedSize) {
  testing::TempDir dir("plot_png");
  const auto png = dir.path() / "plots" / "force.png";
  PlotOptions options = force_options();
  options.width = 640;
  options.height = 360;
  write_plot(png, {ramp("Fz", kRed), ramp("|F|", kBlue)}, options);
  const cv::Mat image = cv::imread(png.string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 640);
  EXPECT_EQ(image.rows, 360);
  EXPECT_EQ(image.type(), CV_8UC3);
  EXPECT_FALSE(std::filesystem::exists(png.string() + ".partial"));
}

TEST(PlotTest, TheSameInputDrawsTheSameImage) {
  const cv::Mat a = draw_plot({ramp("Fz", kRed)}, force_options());
  const cv::Mat b = draw_plot({ramp("Fz", kRed)}, force_options());
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
}

TEST(PlotTest, ASeriesColourAppearsInThePlotArea) {
  const cv::Mat image = draw_plot({ramp("Fz", kRed)}, force_options());
  ASSERT_EQ(image.size(), cv::Size(800, 450));
  // the ramp's flat start runs along the bottom left, far from the legend at the top right
  const cv::Rect lower_left(0, image.rows / 2, image.cols / 2, image.rows / 2);
  EXPECT_GT(count_colour(image, kRed, lower_left), 100);
  EXPECT_EQ(count_colour(image, kBlue), 0);
  // and the background is white around it
  EXPECT_GT(count_colour(image, cv::Scalar(255, 255, 255)), image.rows * image.cols / 2);
}

TEST(PlotTest, ADecayingSeriesIsDrawnOnALogScale) {
  PlotSeries error{"feature error", {}, {}, kBlue};
  for (int i = 0; i <= 200; ++i) {
    error.x.push_back(i * 0.05);
    error.y.push_back(100.0 * std::exp(-0.8 * i * 0.05));  // 100 px down to about 0.03 px
  }
  PlotOptions options;
  options.title = "Visual feature error";
  options.y_label = "error (px)";
  options.log_y = true;
  options.horizontal_lines = {{1.0, "1 px"}};
  const cv::Mat image = draw_plot({error}, options);
  // on a log axis an exponential decay is a straight line: it reaches both the upper and the
  // lower half of the plot, where on a linear axis it would hug the bottom
  const int blue_top = count_colour(image, kBlue, cv::Rect(0, 0, image.cols / 2, image.rows / 2));
  const int blue_bottom =
      count_colour(image, kBlue, cv::Rect(image.cols / 2, image.rows / 2, image.cols / 2, image.rows / 2));
  EXPECT_GT(blue_top, 50);
  EXPECT_GT(blue_bottom, 50);
}

TEST(PlotTest, EmptyAndConstantSeriesDrawWithoutFailing) {
  const cv::Mat none = draw_plot({}, force_options());
  EXPECT_EQ(none.size(), cv::Size(800, 450));
  const cv::Mat empty = draw_plot({PlotSeries{"nothing", {}, {}, kRed}}, PlotOptions{});
  EXPECT_EQ(empty.size(), cv::Size(800, 450));
  // "no data" is drawn in grey in the middle
  EXPECT_GT(cv::countNonZero(cv::Mat(cv::Mat(empty, cv::Rect(300, 150, 200, 150)) != 255).reshape(1)), 0);

  const cv::Mat constant = draw_plot({PlotSeries{"flat", {0.0, 1.0, 2.0}, {3.0, 3.0, 3.0}, kRed}}, PlotOptions{});
  EXPECT_GT(count_colour(constant, kRed), 100);
  const cv::Mat zero = draw_plot({PlotSeries{"zero", {2.0, 2.0}, {0.0, 0.0}, kRed}}, PlotOptions{});
  EXPECT_EQ(zero.size(), cv::Size(800, 450));
  const cv::Mat point = draw_plot({PlotSeries{"one", {1.0}, {1e-3}, kRed}}, log_options());
  EXPECT_GT(count_colour(point, kRed), 10);
}

TEST(PlotTest, BadSeriesThrowNamingTheSeriesAndFile) {
  testing::TempDir dir("plot_bad");
  const auto png = dir.path() / "bad.png";
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::string unequal = input_error_of([&] { write_plot(png, {PlotSeries{"Fz", {0, 1, 2}, {0, 1}, kRed}}, {}); });
  EXPECT_THAT(unequal, HasSubstr("bad.png"));
  EXPECT_THAT(unequal, HasSubstr("'Fz'"));
  EXPECT_THAT(unequal, HasSubstr("x has 3 values, y has 2"));
  EXPECT_THAT(input_error_of([&] {
                draw_plot({ramp("ok", kRed), PlotSeries{"torque", {0, 1}, {0, nan}, kRed}}, {});
              }),
              HasSubstr("'torque': point 1 is not finite"));
  EXPECT_THAT(input_error_of([&] {
                draw_plot({PlotSeries{"err", {0, 1}, {1, 0}, kRed}}, log_options());
              }),
              HasSubstr("'err': point 1 has y = 0"));
  EXPECT_THAT(input_error_of([&] {
                PlotOptions options = log_options();
                options.horizontal_lines = {{-1.0, "limit"}};
                draw_plot({}, options);
              }),
              HasSubstr("'limit'"));
  PlotOptions tiny;
  tiny.width = 10;
  EXPECT_THAT(input_error_of([&] { draw_plot({}, tiny); }), HasSubstr("plot size"));
  EXPECT_FALSE(std::filesystem::exists(png));
}

TEST(PlotTest, BarsOfCategoriesFillUpFromZeroWithTheirErrorBars) {
  PlotOptions options;
  options.title = "Success by scene";
  options.x_categories = {"default", "narrow_books", "wide_books"};
  options.y_min = 0.0;
  options.y_max = 1.0;
  PlotSeries bars{"rate", {0, 1, 2}, {1.0, 0.25, 0.5}, kBlue, PlotStyle::bars, {0.6, 0.05, 0.2}, {1.0, 0.6, 0.8}};
  const cv::Mat image = draw_plot({bars}, options);
  // the first bar is four times the second's height: in a column through each bar's middle
  // (beside its error bar), four times its pixels; the plot area spans about 11%-97% of the width
  const auto middle = [&](int category) {
    const double slot = 0.86 * image.cols / 3.0;
    return static_cast<int>(0.11 * image.cols + slot * (category + 0.5)) + 20;
  };
  const int first = count_colour(image, kBlue, cv::Rect(middle(0), 0, 10, image.rows));
  const int second = count_colour(image, kBlue, cv::Rect(middle(1), 0, 10, image.rows));
  EXPECT_NEAR(first, 4.0 * second, 0.3 * second);
  EXPECT_GT(second, 300);
  // the error bars are drawn in black over the bars
  EXPECT_GT(count_colour(image, cv::Scalar(0, 0, 0), cv::Rect(middle(1) - 25, 40, 10, image.rows / 2)), 5);

  PlotSeries points{"held", {1.0, 2.0, 3.0}, {2.0, 3.0, 4.0}, kRed, PlotStyle::points};
  EXPECT_GT(count_colour(draw_plot({points}, PlotOptions{}), kRed), 20);
}

TEST(PlotTest, BadErrorBarsAndCategoriesAreNamed) {
  PlotSeries lopsided{"rate", {0, 1}, {0.5, 0.5}, kBlue, PlotStyle::bars, {0.1}, {0.9, 0.9}};
  EXPECT_THAT(input_error_of([&] { draw_plot({lopsided}, {}); }), HasSubstr("'rate': error bars need"));
  PlotSeries inverted{"rate", {0}, {0.5}, kBlue, PlotStyle::bars, {0.9}, {0.1}};
  EXPECT_THAT(input_error_of([&] { draw_plot({inverted}, {}); }), HasSubstr("error bar 0"));
  PlotOptions two;
  two.x_categories = {"a", "b"};
  PlotSeries third{"rate", {2}, {0.5}, kBlue, PlotStyle::bars};
  EXPECT_THAT(input_error_of([&] { draw_plot({third}, two); }), HasSubstr("not one of the 2 categories"));
}

TEST(PlotTest, AnUnwritablePathThrowsAndLeavesTheOldFile) {
  testing::TempDir dir("plot_unwritable");
  const auto png = dir.path() / "force.png";
  write_file_atomically(png, "old plot");
  // a folder where the temporary file would go makes the write fail
  std::filesystem::create_directories(png.string() + ".partial");
  const std::string message = input_error_of([&] { write_plot(png, {ramp("Fz", kRed)}, force_options()); });
  EXPECT_THAT(message, HasSubstr("force.png"));
  EXPECT_EQ(testing::read_file(png), "old plot");

  // a parent that is a file
  const std::string under_file = input_error_of([&] { write_plot(png / "x.png", {ramp("Fz", kRed)}, {}); });
  EXPECT_THAT(under_file, HasSubstr("force.png"));
  EXPECT_EQ(testing::read_file(png), "old plot");
}

}  // namespace
}  // namespace librarian::app
