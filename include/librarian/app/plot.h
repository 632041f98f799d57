#pragma once
/// @file
/// Line plots of an episode (force against time, visual-feature error) as images and PNG files.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

namespace librarian::app {

/// One line of a plot: the points (x[i], y[i]) joined in order.
struct PlotSeries {
  std::string name;  ///< shown in the legend and named in errors
  std::vector<double> x;
  std::vector<double> y;  ///< as many values as x
  cv::Scalar colour;      ///< BGR
};

/// What a plot shows besides its series.
struct PlotOptions {
  std::string title;
  std::string x_label;
  std::string y_label;
  int width = 800;   ///< px, at least 200
  int height = 450;  ///< px, at least 150
  std::vector<std::pair<double, std::string>>
      horizontal_lines;                                        ///< y value and a label (targets, limits), drawn dashed
  std::vector<std::pair<double, std::string>> vertical_lines;  ///< x value and a label (phase changes)
  bool log_y = false;                                          ///< log scale for an error decaying exponentially
};

/// Draws a line plot with axes, "nice" tick values and labels, a legend, and writes it as PNG,
/// atomically: readers see the old file or the whole new one.
/// @throws InputError naming the file when it cannot be written, and for series of unequal x/y
/// sizes, non-finite values, or log_y with non-positive y (naming the series).
void write_plot(const std::filesystem::path& png, const std::vector<PlotSeries>& series, const PlotOptions& options);

/// The same plot as a BGR image of options.width x options.height, for tests and video overlays.
/// With no points at all it draws the axes and "no data"; a constant series gets a padded range.
/// @throws InputError as write_plot does for bad series or options.
cv::Mat draw_plot(const std::vector<PlotSeries>& series, const PlotOptions& options);

}  // namespace librarian::app
