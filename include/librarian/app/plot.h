#pragma once
/// @file
/// Plots (an episode's force against time, a batch's success by scene) as images and PNG files.

#include <filesystem>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

namespace librarian::app {

/// How a series is drawn.
enum class PlotStyle {
  line,    ///< the points joined in order
  points,  ///< a marker at each point
  bars,    ///< a bar from 0 up to each point, 0.8 of the closest spacing of x wide
};

/// One series of a plot.
struct PlotSeries {
  std::string name;  ///< shown in the legend and named in errors; empty: not in the legend
  std::vector<double> x;
  std::vector<double> y;  ///< as many values as x
  cv::Scalar colour;      ///< BGR
  PlotStyle style = PlotStyle::line;
  /// error bars from y_low[i] to y_high[i]: both empty, or both as many values as y
  std::vector<double> y_low{};
  std::vector<double> y_high{};
};

/// What a plot shows besides its series.
struct PlotOptions {
  std::string title;
  std::string x_label;
  std::string y_label;
  int width = 800;   ///< px, in [200, 10000]
  int height = 450;  ///< px, in [150, 10000]
  std::vector<std::pair<double, std::string>>
      horizontal_lines;                                        ///< y value and a label (targets, limits), drawn dashed
  std::vector<std::pair<double, std::string>> vertical_lines;  ///< x value and a label (phase changes)
  bool log_y = false;                                          ///< log scale for an error decaying exponentially
  /// names of the x values 0, 1, ... n-1 (scenes, say), written under the axis instead of
  /// numbers; empty: a numeric x axis
  std::vector<std::string> x_categories;
  /// with x_categories: the categories as rows down the left, first on top, and the values
  /// along the bottom (y_label names them; not on a log scale): for many categories or long names
  bool category_rows = false;
  /// a fixed y range (a rate's [0, 1], say) when both are finite and y_min < y_max; NaN: the data's
  double y_min = std::numeric_limits<double>::quiet_NaN();
  double y_max = std::numeric_limits<double>::quiet_NaN();
};

/// Draws a plot with PLplot (its cairo memory device): axes, grid, labels, a legend; and writes
/// it as PNG, atomically: readers see the old file or the whole new one. PLplot is not
/// thread-safe: plots are drawn one at a time, whatever thread asks.
/// @throws InputError naming the file when it cannot be written, and for series of unequal x/y
/// sizes, non-finite values, or log_y with non-positive y (naming the series), and for a
/// category x beyond the categories' count.
void write_plot(const std::filesystem::path& png, const std::vector<PlotSeries>& series, const PlotOptions& options);

/// The same plot as a BGR image of options.width x options.height, for tests and video overlays.
/// With no points at all it draws the axes and "no data"; a constant series gets a padded range.
/// @throws InputError as write_plot does for bad series or options.
cv::Mat draw_plot(const std::vector<PlotSeries>& series, const PlotOptions& options);

}  // namespace librarian::app
