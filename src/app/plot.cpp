#include "librarian/app/plot.h"

#include <plplot/plstream.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "librarian/common/atomic_file.h"
#include "librarian/common/error.h"

namespace librarian::app {
namespace {

// cmap0 entries: 0 background, then fixed colours, then one per series
constexpr PLINT kWhite = 0, kBlack = 1, kGrid = 2, kMarker = 3, kFirstSeries = 4;

std::string series_name(const PlotSeries& series, std::size_t index) {
  return "plot series '" + (series.name.empty() ? "#" + std::to_string(index + 1) : series.name) + "'";
}

void check_error_bars_and_categories(const std::vector<PlotSeries>& series, const PlotOptions& options) {
  for (std::size_t s = 0; s < series.size(); ++s) {
    const PlotSeries& one = series[s];
    const bool none = one.y_low.empty() && one.y_high.empty();
    if (!none && (one.y_low.size() != one.y.size() || one.y_high.size() != one.y.size())) {
      throw InputError(series_name(one, s) + ": error bars need as many low and high values as y (" +
                       std::to_string(one.y.size()) + ")");
    }
    for (std::size_t i = 0; i < one.y_low.size(); ++i) {
      if (!std::isfinite(one.y_low[i]) || !std::isfinite(one.y_high[i]) || one.y_low[i] > one.y_high[i])
        throw InputError(series_name(one, s) + ": error bar " + std::to_string(i) + " is not a finite low <= high");
      if (options.log_y && one.y_low[i] <= 0.0)
        throw InputError(series_name(one, s) + ": error bar " + std::to_string(i) + " reaches y <= 0 on a log scale");
    }
    if (options.x_categories.empty()) continue;
    for (std::size_t i = 0; i < one.x.size(); ++i) {
      const double x = one.x[i];
      if (x < 0.0 || x > static_cast<double>(options.x_categories.size()) - 1.0 || x != std::round(x))
        throw InputError(series_name(one, s) + ": point " + std::to_string(i) + " is not one of the " +
                         std::to_string(options.x_categories.size()) + " categories");
    }
  }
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
  check_error_bars_and_categories(series, options);
  if (options.category_rows && options.log_y) throw InputError("a plot of category rows has no log scale");
}

/// Widens [low, high] when it is empty, so that a constant series lies mid-plot.
void pad_range(double& low, double& high) {
  if (high > low) return;
  const double pad = low == 0.0 ? 1.0 : std::abs(low) * 0.1;
  low -= pad;
  high += pad;
}

// the window: the data's extent with its marker lines and error bars, padded
struct Ranges {
  double x_low, x_high, y_low, y_high;
  std::size_t points = 0;
};

void include_y(Ranges& r, double y) { r.y_low = std::min(r.y_low, y), r.y_high = std::max(r.y_high, y); }

// 0.8 of the closest spacing of the series' x values (0.8 for a single bar)
double bar_width(const std::vector<double>& x) {
  std::vector<double> sorted = x;
  std::sort(sorted.begin(), sorted.end());
  double closest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < sorted.size(); ++i) {
    if (sorted[i] > sorted[i - 1]) closest = std::min(closest, sorted[i] - sorted[i - 1]);
  }
  return 0.8 * (std::isfinite(closest) ? closest : 1.0);
}

Ranges data_ranges(const std::vector<PlotSeries>& series, const PlotOptions& options) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  Ranges r{inf, -inf, inf, -inf};
  for (const PlotSeries& one : series) {
    r.points += one.x.size();
    for (double x : one.x) r.x_low = std::min(r.x_low, x), r.x_high = std::max(r.x_high, x);
    for (double y : one.y) include_y(r, y);
    for (double y : one.y_low) include_y(r, y);
    for (double y : one.y_high) include_y(r, y);
    if (one.style == PlotStyle::bars && !options.log_y && !one.y.empty()) include_y(r, 0.0);
    if (one.style == PlotStyle::bars && !one.x.empty()) {
      // the bars' own width, beyond their centres
      const double half = 0.5 * bar_width(one.x);
      r.x_low = std::min(r.x_low, *std::min_element(one.x.begin(), one.x.end()) - half);
      r.x_high = std::max(r.x_high, *std::max_element(one.x.begin(), one.x.end()) + half);
    }
  }
  for (const auto& line : options.vertical_lines)
    r.x_low = std::min(r.x_low, line.first), r.x_high = std::max(r.x_high, line.first);
  for (const auto& line : options.horizontal_lines) include_y(r, line.first);
  if (r.x_low > r.x_high) r.x_low = 0.0, r.x_high = 1.0;
  if (r.y_low > r.y_high) r.y_low = options.log_y ? 1.0 : 0.0, r.y_high = options.log_y ? 10.0 : 1.0;
  if (!options.x_categories.empty()) {
    r.x_low = -0.5;
    r.x_high = static_cast<double>(options.x_categories.size()) - 0.5;
  }
  if (std::isfinite(options.y_min) && std::isfinite(options.y_max) && options.y_min < options.y_max) {
    r.y_low = options.y_min;
    r.y_high = options.y_max;
  }
  if (options.log_y) {
    r.y_low = std::floor(std::log10(r.y_low));
    r.y_high = std::ceil(std::log10(r.y_high));
    if (r.y_high <= r.y_low) r.y_high = r.y_low + 1.0;
  } else {
    pad_range(r.y_low, r.y_high);
    const double margin = 0.05 * (r.y_high - r.y_low);
    r.y_low -= margin;
    r.y_high += margin;
  }
  pad_range(r.x_low, r.x_high);
  if (!std::isfinite(r.x_high - r.x_low) || !std::isfinite(r.y_high - r.y_low))
    throw InputError("plot values span too wide a range to draw");
  return r;
}

// PLplot's value of y: its log on a log axis
PLFLT plotted(double y, const PlotOptions& options) { return options.log_y ? std::log10(y) : y; }

std::vector<PLFLT> plotted(const std::vector<double>& y, const PlotOptions& options) {
  std::vector<PLFLT> out;
  out.reserve(y.size());
  for (double v : y) out.push_back(plotted(v, options));
  return out;
}

void set_colour(plstream& pls, PLINT index, const cv::Scalar& bgr) {
  pls.scol0(index, static_cast<PLINT>(bgr[2]), static_cast<PLINT>(bgr[1]), static_cast<PLINT>(bgr[0]));
}

// PLplot's character size against its default, from the plot's size (1 at 800x450)
double text_scale(const PlotOptions& options) {
  return std::clamp(std::min(options.width / 800.0, options.height / 450.0), 0.6, 1.5);
}

bool has_legend(const std::vector<PlotSeries>& series) {
  return std::any_of(series.begin(), series.end(), [](const PlotSeries& one) { return !one.name.empty(); });
}

// category names in two rows when one row would run them together (PLplot's characters are
// about 9 px wide at the default size)
bool staggered(const PlotOptions& options) {
  if (options.x_categories.empty()) return false;
  std::size_t longest = 0;
  for (const std::string& name : options.x_categories) longest = std::max(longest, name.size());
  const double slot = 0.86 * options.width / static_cast<double>(options.x_categories.size());
  return static_cast<double>(longest) * 9.0 * text_scale(options) > 0.9 * slot;
}

// PLplot's calls in the plot's own terms: x along the series, y their values. With the
// categories as rows (PlotOptions::category_rows) the two swap on the page
struct Canvas {
  plstream& pls;
  bool rows = false;
  void line(PLINT n, const PLFLT* x, const PLFLT* y) { rows ? pls.line(n, y, x) : pls.line(n, x, y); }
  void fill(PLINT n, const PLFLT* x, const PLFLT* y) { rows ? pls.fill(n, y, x) : pls.fill(n, x, y); }
  void points(PLINT n, const PLFLT* x, const PLFLT* y) { rows ? pls.poin(n, y, x, 17) : pls.poin(n, x, y, 17); }
  void error_bars(PLINT n, const PLFLT* x, const PLFLT* low, const PLFLT* high) {
    rows ? pls.errx(n, low, high, x) : pls.erry(n, x, low, high);
  }
  // level text at (x, y), justified 0 (left) to 1 (right)
  void text(PLFLT x, PLFLT y, PLFLT just, const std::string& t) {
    rows ? pls.ptex(y, x, 1.0, 0.0, just, t.c_str()) : pls.ptex(x, y, 1.0, 0.0, just, t.c_str());
  }
};

// the categories down the left, the values along the bottom: room for the longest name
void draw_row_frame(plstream& pls, const Ranges& r, const PlotOptions& options, bool legend) {
  std::size_t longest = 0;
  for (const std::string& name : options.x_categories) longest = std::max(longest, name.size());
  const double char_width = 10.0 * text_scale(options) / options.width;
  const double left = std::clamp(0.03 + static_cast<double>(longest) * char_width, 0.11, 0.6);
  const double top = 0.97 - (options.title.empty() ? 0.0 : 0.06 * 450.0 / options.height) -
                     (legend ? 0.08 * 450.0 / options.height : 0.0);
  pls.adv(0);
  pls.vpor(left, 0.97, (options.y_label.empty() ? 0.08 : 0.15) * 450.0 / options.height, top);
  pls.wind(r.y_low, r.y_high, r.x_high, r.x_low);  // the first category on top
  pls.col0(kGrid);
  pls.width(1.0);
  pls.box("g", 0.0, 0, "", 0.0, 0);
  pls.col0(kBlack);
  pls.box("bcnst", 0.0, 0, "bc", 0.0, 0);
  const double n = static_cast<double>(options.x_categories.size());
  for (std::size_t i = 0; i < options.x_categories.size(); ++i) {
    pls.mtex("lv", 0.8, 1.0 - (static_cast<double>(i) + 0.5) / n, 1.0, options.x_categories[i].c_str());
  }
  pls.mtex("b", 3.2, 0.5, 0.5, options.y_label.c_str());
  pls.mtex("t", legend ? 3.6 : 1.2, 0.5, 0.5, options.title.c_str());
}

// the viewport, the grid under everything, the frame and the labels; the legend (a row above
// the plot) and the category names get their own room, so no text runs into another
void draw_frame(plstream& pls, const Ranges& r, const PlotOptions& options, bool legend) {
  if (options.category_rows && !options.x_categories.empty()) return draw_row_frame(pls, r, options, legend);
  const bool two_rows = staggered(options);
  const double bottom = (options.x_label.empty() ? 0.08 : 0.15) + (two_rows ? 0.05 : 0.0);
  const double top = 0.97 - (options.title.empty() ? 0.0 : 0.06) - (legend ? 0.08 : 0.0);
  pls.adv(0);
  pls.vpor(0.11, 0.97, bottom, top);
  pls.wind(r.x_low, r.x_high, r.y_low, r.y_high);
  pls.col0(kGrid);
  pls.width(1.0);
  pls.box(options.x_categories.empty() ? "g" : "", 0.0, 0, options.log_y ? "gl" : "g", 0.0, 0);
  pls.col0(kBlack);
  pls.box(options.x_categories.empty() ? "bcnst" : "bc", 0.0, 0, options.log_y ? "bcnstlv" : "bcnstv", 0.0, 0);
  for (std::size_t i = 0; i < options.x_categories.size(); ++i) {
    const double at = (static_cast<double>(i) + 0.5) / static_cast<double>(options.x_categories.size());
    pls.mtex("b", two_rows && i % 2 == 1 ? 2.9 : 1.5, at, 0.5, options.x_categories[i].c_str());
  }
  pls.mtex("b", two_rows ? 4.6 : 3.2, 0.5, 0.5, options.x_label.c_str());
  pls.mtex("l", 5.0, 0.5, 0.5, options.y_label.c_str());
  pls.mtex("t", legend ? 3.6 : 1.2, 0.5, 0.5, options.title.c_str());
}

void draw_marker_lines(Canvas& c, const Ranges& r, const PlotOptions& options) {
  c.pls.col0(kMarker);
  c.pls.lsty(2);
  c.pls.width(1.0);
  for (const auto& [y, label] : options.horizontal_lines) {
    const PLFLT x[2] = {r.x_low, r.x_high}, v[2] = {plotted(y, options), plotted(y, options)};
    c.line(2, x, v);
    if (c.rows) {
      c.text(r.x_low - 0.02 * (r.x_low - r.x_high), v[0] + 0.005 * (r.y_high - r.y_low), 0.0, label);
    } else {
      c.text(r.x_high - 0.01 * (r.x_high - r.x_low), v[0] + 0.015 * (r.y_high - r.y_low), 1.0, label);
    }
  }
  // each label in the first row down from the top that it does not run into (about 9 px a
  // character over the 86% of the width the plot area spans)
  const double world_per_char = 9.0 * text_scale(options) / (0.86 * options.width) * (r.x_high - r.x_low);
  std::vector<double> row_ends;
  for (const auto& [x, label] : options.vertical_lines) {
    const PLFLT u[2] = {x, x}, y[2] = {r.y_low, r.y_high};
    c.line(2, u, y);
    const double start = x + 0.005 * (r.x_high - r.x_low);
    std::size_t row = 0;
    while (row < row_ends.size() && start < row_ends[row]) ++row;
    if (row == row_ends.size()) row_ends.push_back(0.0);
    row_ends[row] = start + world_per_char * static_cast<double>(label.size() + 1);
    c.text(start, r.y_high - (0.03 + 0.06 * static_cast<double>(row)) * (r.y_high - r.y_low), 0.0, label);
  }
  c.pls.lsty(1);
}

void draw_bars(Canvas& c, const PlotSeries& one, const Ranges& r, const PlotOptions& options) {
  const double half = 0.5 * bar_width(one.x);
  const PLFLT base = options.log_y ? r.y_low : 0.0;
  for (std::size_t i = 0; i < one.x.size(); ++i) {
    const PLFLT top = plotted(one.y[i], options);
    if (top == base) continue;  // an empty bin: no sliver of a bar
    const PLFLT x[4] = {one.x[i] - half, one.x[i] + half, one.x[i] + half, one.x[i] - half};
    const PLFLT y[4] = {base, base, top, top};
    c.fill(4, x, y);
  }
}

void draw_series(Canvas& c, const std::vector<PlotSeries>& series, const Ranges& r, const PlotOptions& options) {
  for (std::size_t s = 0; s < series.size(); ++s) {
    const PlotSeries& one = series[s];
    if (one.x.empty()) continue;
    c.pls.col0(kFirstSeries + static_cast<PLINT>(s));
    c.pls.width(2.0);
    std::vector<PLFLT> x(one.x.begin(), one.x.end());
    std::vector<PLFLT> y = plotted(one.y, options);
    const PLINT n = static_cast<PLINT>(x.size());
    if (one.style == PlotStyle::bars) {
      draw_bars(c, one, r, options);
    } else if (one.style == PlotStyle::points || n == 1) {
      c.pls.ssym(0.0, 1.2);
      c.points(n, x.data(), y.data());
    } else {
      c.line(n, x.data(), y.data());
    }
    if (!one.y_low.empty()) {
      c.pls.col0(one.style == PlotStyle::bars ? kBlack : kFirstSeries + static_cast<PLINT>(s));
      c.pls.width(1.0);
      std::vector<PLFLT> low = plotted(one.y_low, options), high = plotted(one.y_high, options);
      c.error_bars(n, x.data(), low.data(), high.data());
    }
  }
}

// a row above the plot area
void draw_legend(plstream& pls, const std::vector<PlotSeries>& series) {
  std::vector<PLINT> kinds, text_colours, colours, styles, box_patterns, symbol_numbers;
  std::vector<PLFLT> widths, box_scales, box_widths, symbol_scales;
  std::vector<const char*> texts, symbols;
  for (std::size_t s = 0; s < series.size(); ++s) {
    if (series[s].name.empty()) continue;
    const PlotStyle style = series[s].style;
    kinds.push_back(style == PlotStyle::bars     ? PL_LEGEND_COLOR_BOX
                    : style == PlotStyle::points ? PL_LEGEND_SYMBOL
                                                 : PL_LEGEND_LINE);
    text_colours.push_back(kBlack);
    colours.push_back(kFirstSeries + static_cast<PLINT>(s));
    styles.push_back(1);
    widths.push_back(2.0);
    box_patterns.push_back(0);
    box_scales.push_back(0.8);
    box_widths.push_back(1.0);
    symbol_numbers.push_back(1);
    symbol_scales.push_back(1.2);
    symbols.push_back("#(728)");
    texts.push_back(series[s].name.c_str());
  }
  if (texts.empty()) return;
  PLFLT legend_width = 0.0, legend_height = 0.0;
  pls.width(1.0);
  pls.legend(&legend_width, &legend_height, PL_LEGEND_BACKGROUND, PL_POSITION_TOP | PL_POSITION_OUTSIDE, 0.0, 0.01,
             0.05, kWhite, kGrid, 1, 1, static_cast<PLINT>(texts.size()), static_cast<PLINT>(texts.size()),
             kinds.data(), 1.0, 0.9, 2.0, 0.0, text_colours.data(), texts.data(), colours.data(), box_patterns.data(),
             box_scales.data(), box_widths.data(), colours.data(), styles.data(), widths.data(), colours.data(),
             symbol_scales.data(), symbol_numbers.data(), symbols.data());
}

void draw_no_data(Canvas& c, const Ranges& r) {
  c.pls.col0(kMarker);
  c.text(0.5 * (r.x_low + r.x_high), 0.5 * (r.y_low + r.y_high), 0.5, "no data");
}

// PLplot keeps global state behind its streams
std::mutex& plplot_mutex() {
  static std::mutex mutex;
  return mutex;
}

// a stream drawing into `rgba` in white, black, greys and the series' colours
void begin(plstream& pls, std::vector<unsigned char>& rgba, const std::vector<PlotSeries>& series,
           const PlotOptions& options) {
  pls.sdev("memcairo");
  pls.scmap0n(kFirstSeries + static_cast<PLINT>(std::max<std::size_t>(series.size(), 1)));
  set_colour(pls, kWhite, cv::Scalar(255, 255, 255));
  set_colour(pls, kBlack, cv::Scalar(0, 0, 0));
  set_colour(pls, kGrid, cv::Scalar(225, 225, 225));
  set_colour(pls, kMarker, cv::Scalar(90, 90, 90));
  for (std::size_t s = 0; s < series.size(); ++s)
    set_colour(pls, kFirstSeries + static_cast<PLINT>(s), series[s].colour);
  pls.smema(options.width, options.height, rgba.data());
  pls.init();
  pls.schr(0.0, text_scale(options));
}

}  // namespace

cv::Mat draw_plot(const std::vector<PlotSeries>& series, const PlotOptions& options) {
  check_inputs(series, options);
  const Ranges ranges = data_ranges(series, options);
  std::vector<unsigned char> rgba(static_cast<std::size_t>(options.width) * options.height * 4, 255);
  {
    const std::lock_guard<std::mutex> lock(plplot_mutex());
    plstream pls;
    begin(pls, rgba, series, options);
    draw_frame(pls, ranges, options, has_legend(series));
    Canvas canvas{pls, options.category_rows && !options.x_categories.empty()};
    draw_marker_lines(canvas, ranges, options);
    draw_series(canvas, series, ranges, options);
    if (ranges.points == 0) draw_no_data(canvas, ranges);
    draw_legend(pls, series);
    pls.eop();
  }  // the stream ends here: the memory holds the image
  const cv::Mat drawn(options.height, options.width, CV_8UC4, rgba.data());
  cv::Mat image;
  cv::cvtColor(drawn, image, cv::COLOR_RGBA2BGR);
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
