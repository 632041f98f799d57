#include "librarian/app/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "librarian/common/atomic_file.h"
#include "librarian/common/error.h"

namespace librarian::app {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kTickScale = 0.4;
constexpr double kLabelScale = 0.5;
constexpr double kTitleScale = 0.6;
constexpr int kShift = 4;  // sub-pixel bits for cv::line, so slow slopes do not staircase
const cv::Scalar kBlack(0, 0, 0);
const cv::Scalar kGrid(228, 228, 228);
const cv::Scalar kMarker(90, 90, 90);

std::string series_name(const PlotSeries& series, std::size_t index) {
  return "plot series '" + (series.name.empty() ? "#" + std::to_string(index + 1) : series.name) + "'";
}

void check_inputs(const std::vector<PlotSeries>& series, const PlotOptions& options) {
  if (options.width < 200 || options.height < 150 || options.width > 10000 || options.height > 10000) {
    throw InputError("plot size " + std::to_string(options.width) + "x" + std::to_string(options.height) +
                     " px: it must be between 200x150 and 10000x10000");
  }
  for (std::size_t s = 0; s < series.size(); ++s) {
    const PlotSeries& one = series[s];
    if (one.x.size() != one.y.size()) {
      throw InputError(series_name(one, s) + ": x has " + std::to_string(one.x.size()) + " values, y has " +
                       std::to_string(one.y.size()));
    }
    for (std::size_t i = 0; i < one.x.size(); ++i) {
      if (!std::isfinite(one.x[i]) || !std::isfinite(one.y[i])) {
        throw InputError(series_name(one, s) + ": point " + std::to_string(i) + " is not finite");
      }
      if (options.log_y && one.y[i] <= 0.0) {
        throw InputError(series_name(one, s) + ": point " + std::to_string(i) + " has y = " + std::to_string(one.y[i]) +
                         "; a log-scale plot needs y > 0");
      }
    }
  }
  for (const auto& [y, label] : options.horizontal_lines) {
    if (!std::isfinite(y)) throw InputError("plot line '" + label + "': y is not finite");
    if (options.log_y && y <= 0.0) {
      throw InputError("plot line '" + label + "': y = " + std::to_string(y) + "; a log-scale plot needs y > 0");
    }
  }
  for (const auto& [x, label] : options.vertical_lines) {
    if (!std::isfinite(x)) throw InputError("plot line '" + label + "': x is not finite");
  }
}

/// An axis: its drawn range (in log10 units on a log axis), tick positions and their labels.
struct Axis {
  double low = 0.0;
  double high = 1.0;
  std::vector<double> ticks;
  std::vector<std::string> labels;
};

/// Heckbert's "nice numbers": 1, 2 or 5 times a power of ten.
double nice_number(double range, bool round) {
  const double exponent = std::floor(std::log10(range));
  const double fraction = range / std::pow(10.0, exponent);
  double nice = 10.0;
  if (round) {
    nice = fraction < 1.5 ? 1.0 : fraction < 3.0 ? 2.0 : fraction < 7.0 ? 5.0 : 10.0;
  } else {
    nice = fraction <= 1.0 ? 1.0 : fraction <= 2.0 ? 2.0 : fraction <= 5.0 ? 5.0 : 10.0;
  }
  return nice * std::pow(10.0, exponent);
}

/// Widens [low, high] when it is empty, so that a constant series lies mid-plot.
void pad_range(double& low, double& high) {
  if (high > low) return;
  const double pad = low == 0.0 ? 1.0 : std::abs(low) * 0.1;
  low -= pad;
  high += pad;
}

Axis linear_axis(double low, double high, int max_ticks) {
  pad_range(low, high);
  if (!std::isfinite(high - low)) throw InputError("plot values span too wide a range to draw");
  const double step = nice_number(nice_number(high - low, false) / std::max(1, max_ticks - 1), true);
  Axis axis;
  axis.low = std::floor(low / step) * step;
  axis.high = std::ceil(high / step) * step;
  // the step is 1, 2 or 5 times 10^k: that many decimals show every tick exactly
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  const long count = std::lround((axis.high - axis.low) / step);
  for (long i = 0; i <= count; ++i) {
    double value = axis.low + static_cast<double>(i) * step;
    if (std::abs(value) < step * 1e-6) value = 0.0;  // no "-0.0"
    char text[64];
    std::snprintf(text, sizeof text, "%.*f", decimals, value);
    axis.ticks.push_back(value);
    axis.labels.emplace_back(text);
  }
  return axis;
}

/// A log axis spans whole decades and ticks at powers of ten.
Axis log_axis(double low, double high, int max_ticks) {
  Axis axis;
  axis.low = std::floor(std::log10(low));
  axis.high = std::ceil(std::log10(high));
  if (axis.high <= axis.low) axis.high = axis.low + 1.0;
  const int decades = static_cast<int>(axis.high - axis.low);
  const int every = std::max(1, (decades + max_ticks - 1) / std::max(1, max_ticks));
  for (int k = static_cast<int>(axis.low); k <= static_cast<int>(axis.high); k += every) {
    char text[64];
    if (k >= -3 && k <= 4) {
      std::snprintf(text, sizeof text, "%g", std::pow(10.0, k));
    } else {
      std::snprintf(text, sizeof text, "1e%d", k);
    }
    axis.ticks.push_back(static_cast<double>(k));
    axis.labels.emplace_back(text);
  }
  return axis;
}

cv::Size text_size(const std::string& text, double scale, int* baseline = nullptr) {
  int ignored = 0;
  return cv::getTextSize(text, kFont, scale, 1, baseline ? baseline : &ignored);
}

void put_text(cv::Mat& image, const std::string& text, cv::Point origin, double scale, const cv::Scalar& colour) {
  cv::putText(image, text, origin, kFont, scale, colour, 1, cv::LINE_AA);
}

cv::Point fixed(double x, double y) {
  return {static_cast<int>(std::lround(x * (1 << kShift))), static_cast<int>(std::lround(y * (1 << kShift)))};
}

void dashed_line(cv::Mat& image, cv::Point2d from, cv::Point2d to, const cv::Scalar& colour) {
  const double length = std::hypot(to.x - from.x, to.y - from.y);
  const double dash = 8.0, gap = 5.0;
  for (double at = 0.0; at < length; at += dash + gap) {
    const double end = std::min(length, at + dash);
    const cv::Point2d a = from + (to - from) * (at / length), b = from + (to - from) * (end / length);
    cv::line(image, fixed(a.x, a.y), fixed(b.x, b.y), colour, 1, cv::LINE_AA, kShift);
  }
}

}  // namespace

namespace {

// the data's extent, with the marker lines inside it
struct Ranges {
  double x_low, x_high, y_low, y_high;
  std::size_t points = 0;
};

Ranges data_ranges(const std::vector<PlotSeries>& series, const PlotOptions& options) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  Ranges r{inf, -inf, inf, -inf};
  for (const PlotSeries& one : series) {
    r.points += one.x.size();
    for (double x : one.x) r.x_low = std::min(r.x_low, x), r.x_high = std::max(r.x_high, x);
    for (double y : one.y) r.y_low = std::min(r.y_low, y), r.y_high = std::max(r.y_high, y);
  }
  for (const auto& line : options.vertical_lines)
    r.x_low = std::min(r.x_low, line.first), r.x_high = std::max(r.x_high, line.first);
  for (const auto& line : options.horizontal_lines)
    r.y_low = std::min(r.y_low, line.first), r.y_high = std::max(r.y_high, line.first);
  if (r.x_low > r.x_high) r.x_low = 0.0, r.x_high = 1.0;
  if (r.y_low > r.y_high) r.y_low = options.log_y ? 1.0 : 0.0, r.y_high = options.log_y ? 10.0 : 1.0;
  return r;
}

// the plot area and its axes, and where a value lands in the image
struct Frame {
  cv::Rect area;
  Axis x_axis, y_axis;
  bool log_y = false;
  double to_x(double x) const { return area.x + (x - x_axis.low) / (x_axis.high - x_axis.low) * (area.width - 1); }
  // ticks are in axis units (log10 on a log axis)
  double tick_y(double tick) const {
    return area.y + area.height - 1 - (tick - y_axis.low) / (y_axis.high - y_axis.low) * (area.height - 1);
  }
  double to_y(double y) const { return tick_y(log_y ? std::log10(y) : y); }
};

// the y axis first, since its labels' width sets the left margin and so the x axis
Frame layout(const Ranges& r, const PlotOptions& options) {
  Frame f;
  f.log_y = options.log_y;
  const int top = options.title.empty() ? 16 : 38;
  const int bottom = options.x_label.empty() ? 30 : 54;
  const int plot_height = options.height - top - bottom;
  const int y_ticks = std::max(2, plot_height / 45);
  f.y_axis = options.log_y ? log_axis(r.y_low, r.y_high, y_ticks) : linear_axis(r.y_low, r.y_high, y_ticks);
  int label_width = 0;
  for (const std::string& label : f.y_axis.labels)
    label_width = std::max(label_width, text_size(label, kTickScale).width);
  int y_label_height = 0;
  if (!options.y_label.empty()) {
    int baseline = 0;
    y_label_height = text_size(options.y_label, kLabelScale, &baseline).height + baseline;
  }
  const int left = std::min(options.width / 3, 10 + label_width + (y_label_height > 0 ? y_label_height + 10 : 0));
  const int right = 20;
  f.area = cv::Rect(left, top, options.width - left - right, plot_height);
  f.x_axis = linear_axis(r.x_low, r.x_high, std::max(2, f.area.width / 90));
  return f;
}

void draw_grid(cv::Mat& image, const Frame& f) {
  for (double tick : f.x_axis.ticks) {
    const int px = static_cast<int>(std::lround(f.to_x(tick)));
    cv::line(image, {px, f.area.y}, {px, f.area.y + f.area.height - 1}, kGrid, 1);
  }
  for (double tick : f.y_axis.ticks) {
    const int py = static_cast<int>(std::lround(f.tick_y(tick)));
    cv::line(image, {f.area.x, py}, {f.area.x + f.area.width - 1, py}, kGrid, 1);
  }
}

void draw_marker_lines(cv::Mat& image, const Frame& f, const PlotOptions& options) {
  const cv::Rect& area = f.area;
  for (const auto& [x, label] : options.vertical_lines) {
    const double px = f.to_x(x);
    dashed_line(image, {px, static_cast<double>(area.y)}, {px, static_cast<double>(area.y + area.height - 1)}, kMarker);
    const int width = text_size(label, kTickScale).width;
    // beside the line, on the side with room
    const int tx = px + 4 + width < area.x + area.width ? static_cast<int>(px) + 4 : static_cast<int>(px) - 4 - width;
    put_text(image, label, {tx, area.y + 14}, kTickScale, kMarker);
  }
  for (const auto& [y, label] : options.horizontal_lines) {
    const double py = f.to_y(y);
    dashed_line(image, {static_cast<double>(area.x), py}, {static_cast<double>(area.x + area.width - 1), py}, kMarker);
    const int height = text_size(label, kTickScale).height;
    const int ty = py - 4 - height > area.y ? static_cast<int>(py) - 4 : static_cast<int>(py) + 4 + height;
    put_text(image, label, {area.x + 4, ty}, kTickScale, kMarker);
  }
}

void draw_series(cv::Mat& image, const Frame& f, const std::vector<PlotSeries>& series, std::size_t points) {
  for (const PlotSeries& one : series) {
    if (one.x.size() == 1) {
      cv::circle(image, fixed(f.to_x(one.x[0]), f.to_y(one.y[0])), 3 << kShift, one.colour, cv::FILLED, cv::LINE_AA,
                 kShift);
    }
    for (std::size_t i = 1; i < one.x.size(); ++i) {
      cv::line(image, fixed(f.to_x(one.x[i - 1]), f.to_y(one.y[i - 1])), fixed(f.to_x(one.x[i]), f.to_y(one.y[i])),
               one.colour, 2, cv::LINE_AA, kShift);
    }
  }
  if (points != 0) return;
  const cv::Size size = text_size("no data", kTitleScale);
  const cv::Point origin(f.area.x + (f.area.width - size.width) / 2, f.area.y + (f.area.height + size.height) / 2);
  // on a clear patch: the marker lines may cross the middle
  cv::rectangle(image, cv::Rect(origin.x - 6, origin.y - size.height - 6, size.width + 12, size.height + 12),
                cv::Scalar(255, 255, 255), cv::FILLED);
  put_text(image, "no data", origin, kTitleScale, kMarker);
}

// the axes, their ticks and the ticks' labels
void draw_axes(cv::Mat& image, const Frame& f) {
  const cv::Rect& area = f.area;
  cv::rectangle(image, area, kBlack, 1);
  for (std::size_t i = 0; i < f.x_axis.ticks.size(); ++i) {
    const int px = static_cast<int>(std::lround(f.to_x(f.x_axis.ticks[i])));
    const int bottom_edge = area.y + area.height - 1;
    cv::line(image, {px, bottom_edge}, {px, bottom_edge + 5}, kBlack, 1);
    const cv::Size size = text_size(f.x_axis.labels[i], kTickScale);
    put_text(image, f.x_axis.labels[i], {px - size.width / 2, bottom_edge + 9 + size.height}, kTickScale, kBlack);
  }
  for (std::size_t i = 0; i < f.y_axis.ticks.size(); ++i) {
    const int py = static_cast<int>(std::lround(f.tick_y(f.y_axis.ticks[i])));
    cv::line(image, {area.x - 5, py}, {area.x, py}, kBlack, 1);
    const cv::Size size = text_size(f.y_axis.labels[i], kTickScale);
    put_text(image, f.y_axis.labels[i], {area.x - 8 - size.width, py + size.height / 2}, kTickScale, kBlack);
  }
}

void draw_titles(cv::Mat& image, const Frame& f, const PlotOptions& options) {
  if (!options.title.empty()) {
    const cv::Size size = text_size(options.title, kTitleScale);
    put_text(image, options.title, {(options.width - size.width) / 2, 12 + size.height}, kTitleScale, kBlack);
  }
  if (!options.x_label.empty()) {
    const cv::Size size = text_size(options.x_label, kLabelScale);
    put_text(image, options.x_label, {f.area.x + (f.area.width - size.width) / 2, options.height - 10}, kLabelScale,
             kBlack);
  }
  if (options.y_label.empty()) return;
  // putText draws only horizontally: draw the label flat, then turn it a quarter
  int baseline = 0;
  const cv::Size size = text_size(options.y_label, kLabelScale, &baseline);
  cv::Mat flat(size.height + baseline + 2, size.width + 2, CV_8UC3, cv::Scalar(255, 255, 255));
  put_text(flat, options.y_label, {1, size.height + 1}, kLabelScale, kBlack);
  cv::Mat turned;
  cv::rotate(flat, turned, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Point origin(6, f.area.y + (f.area.height - turned.rows) / 2);
  // a label longer than the image is cut, not an error
  const cv::Rect place = cv::Rect(origin, turned.size()) & cv::Rect(0, 0, image.cols, image.rows);
  if (place.area() > 0) turned(place - origin).copyTo(image(place));
}

// upper right inside the plot area
void draw_legend(cv::Mat& image, const Frame& f, const std::vector<PlotSeries>& series) {
  std::vector<const PlotSeries*> named;
  for (const PlotSeries& one : series) {
    if (!one.name.empty()) named.push_back(&one);
  }
  if (named.empty()) return;
  constexpr int sample = 24, row = 18, pad = 6;
  int width = 0;
  for (const PlotSeries* one : named) width = std::max(width, text_size(one->name, kTickScale).width);
  const cv::Rect box(f.area.x + f.area.width - 8 - (pad + sample + 6 + width + pad), f.area.y + 8,
                     pad + sample + 6 + width + pad, pad + row * static_cast<int>(named.size()) + pad / 2);
  cv::rectangle(image, box, cv::Scalar(255, 255, 255), cv::FILLED);
  cv::rectangle(image, box, cv::Scalar(160, 160, 160), 1);
  for (std::size_t i = 0; i < named.size(); ++i) {
    const int middle = box.y + pad + row * static_cast<int>(i) + row / 2 - 2;
    cv::line(image, {box.x + pad, middle}, {box.x + pad + sample, middle}, named[i]->colour, 2, cv::LINE_AA);
    put_text(image, named[i]->name, {box.x + pad + sample + 6, middle + 5}, kTickScale, kBlack);
  }
}

}  // namespace

cv::Mat draw_plot(const std::vector<PlotSeries>& series, const PlotOptions& options) {
  check_inputs(series, options);
  const Ranges ranges = data_ranges(series, options);
  const Frame frame = layout(ranges, options);
  cv::Mat image(options.height, options.width, CV_8UC3, cv::Scalar(255, 255, 255));
  draw_grid(image, frame);
  draw_marker_lines(image, frame, options);
  draw_series(image, frame, series, ranges.points);
  draw_axes(image, frame);
  draw_titles(image, frame, options);
  draw_legend(image, frame, series);
  return image;
}

void write_plot(const std::filesystem::path& png, const std::vector<PlotSeries>& series, const PlotOptions& options) {
  cv::Mat image;
  try {
    image = draw_plot(series, options);
  } catch (const InputError& error) {
    throw InputError(png.string() + ": " + error.what());
  }
  std::vector<unsigned char> bytes;
  if (!cv::imencode(".png", image, bytes)) throw InputError(png.string() + ": cannot encode the plot as PNG");
  try {
    write_file_atomically(png, std::string(bytes.begin(), bytes.end()));
  } catch (const RuntimeError& error) {
    // the message already names the file; a path the user gave that cannot be written is their input
    throw InputError(error.what());
  }
}

}  // namespace librarian::app
