#include "librarian/vision/spine_measurement.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "librarian/common/error.h"

namespace librarian::vision {
namespace {

// rows [y0, y1) of the image that the strip of spine takes
struct Band {
  int y0 = 0;
  int y1 = 0;
};

// one column of the strip, sheared along the label's sides
struct Column {
  cv::Vec3d colour;
  bool inside = true;  // every sample of it within the image
};

void check(const cv::Mat& image, const SpineParameters& p) {
  if (image.empty()) throw InputError("spine measurement: the image is empty");
  if (image.type() != CV_8UC3 && image.type() != CV_8UC1)
    throw InputError("spine measurement: the image must be 8-bit grey or BGR");
  if (!(p.band_height > 0.0 && p.band_gap >= 0.0 && p.contrast > 0.0 && p.min_difference > 0.0 && p.reach > 0.0 &&
        p.smoothing >= 0))
    throw InputError(
        "spine measurement: band_height, contrast, min_difference and reach must be positive, band_gap and "
        "smoothing not negative");
}

// dx per dy of the label's left and right sides
double side_slope(const LabelQuad& label) {
  const auto& c = label.corners;
  double sum = 0.0;
  int sides = 0;
  for (const auto& [top, bottom] : {std::pair{c[0], c[3]}, std::pair{c[1], c[2]}}) {
    if (bottom.y - top.y > 1.0F) {
      sum += (bottom.x - top.x) / (bottom.y - top.y);
      ++sides;
    }
  }
  return sides > 0 ? sum / sides : 0.0;
}

std::optional<Band> spine_band(const LabelQuad& label, int rows, const SpineParameters& p) {
  const auto& c = label.corners;
  const double top = std::min(c[0].y, c[1].y), bottom = std::max(c[2].y, c[3].y);
  const double height = label_height(label);
  const int gap = static_cast<int>(std::ceil(p.band_gap * height));
  const int wanted = std::max(2, static_cast<int>(std::lround(p.band_height * height)));
  Band above{0, static_cast<int>(std::floor(top)) - gap};
  above.y0 = std::max(0, above.y1 - wanted);
  if (2 * (above.y1 - above.y0) >= wanted) return above;
  Band below{static_cast<int>(std::ceil(bottom)) + gap, 0};
  below.y1 = std::min(rows, below.y0 + wanted);
  if (2 * (below.y1 - below.y0) >= wanted) return below;
  return std::nullopt;
}

cv::Vec3d pixel(const cv::Mat& image, int y, int x) {
  if (image.channels() == 1) {
    const double v = image.at<unsigned char>(y, x);
    return {v, v, v};
  }
  const cv::Vec3b& p = image.at<cv::Vec3b>(y, x);
  return {static_cast<double>(p[0]), static_cast<double>(p[1]), static_cast<double>(p[2])};
}

// the mean colour of column x0 (at `row`) over the band, following `slope`
Column column(const cv::Mat& image, const Band& band, double row, double slope, int x0) {
  Column out{cv::Vec3d(0.0, 0.0, 0.0), true};
  for (int y = band.y0; y < band.y1; ++y) {
    const int x = static_cast<int>(std::lround(x0 + (y - row) * slope));
    if (x < 0 || x >= image.cols) {
      out.inside = false;
      return out;
    }
    out.colour += pixel(image, y, x);
  }
  out.colour /= static_cast<double>(band.y1 - band.y0);
  return out;
}

double median(std::vector<double> values) {
  std::nth_element(values.begin(), values.begin() + static_cast<long>(values.size() / 2), values.end());
  return values[values.size() / 2];
}

double quantile(std::vector<double> values, double q) {
  const auto k = static_cast<long>(std::floor(q * static_cast<double>(values.size() - 1)));
  std::nth_element(values.begin(), values.begin() + k, values.end());
  return values[static_cast<std::size_t>(k)];
}

// the strip's columns from x0 to x1 (at `row`), their distances from the spine's colour, and
// the threshold off the spine; the spine's colour is taken over columns [r0, r1]
struct Profile {
  int x0 = 0;
  std::vector<Column> columns;
  std::vector<double> distance;      // of the smoothed columns
  std::vector<double> raw_distance;  // of the columns themselves
  double threshold = 0.0;
};

// the columns' colours, each averaged with its neighbours within `radius` (the spines' grain
// is finer than that); a column beside one outside the image is outside too
std::vector<Column> smoothed(const std::vector<Column>& columns, int radius) {
  std::vector<Column> out(columns.size());
  const auto n = static_cast<int>(columns.size());
  for (int i = 0; i < n; ++i) {
    Column& c = out[static_cast<std::size_t>(i)];
    c.colour = cv::Vec3d(0.0, 0.0, 0.0);
    int used = 0;
    for (int j = std::max(0, i - radius); j <= std::min(n - 1, i + radius); ++j) {
      const Column& near = columns[static_cast<std::size_t>(j)];
      c.inside = c.inside && near.inside;
      c.colour += near.colour;
      ++used;
    }
    c.colour /= static_cast<double>(used);
  }
  return out;
}

Profile profile(const cv::Mat& image, const Band& band, double row, double slope, int x0, int x1, int r0, int r1,
                const SpineParameters& p) {
  Profile out;
  out.x0 = x0;
  std::vector<Column> raw;
  for (int x = x0; x <= x1; ++x) raw.push_back(column(image, band, row, slope, x));
  out.columns = smoothed(raw, p.smoothing);
  std::vector<double> channel[3];
  for (int x = r0; x <= r1; ++x) {
    const Column& c = out.columns[static_cast<std::size_t>(x - x0)];
    for (int k = 0; k < 3; ++k) channel[k].push_back(c.colour[k]);
  }
  const cv::Vec3d spine(median(channel[0]), median(channel[1]), median(channel[2]));
  for (const Column& c : out.columns) out.distance.push_back(cv::norm(c.colour - spine));
  for (const Column& c : raw) out.raw_distance.push_back(cv::norm(c.colour - spine));
  std::vector<double> reference(out.distance.begin() + (r0 - x0), out.distance.begin() + (r1 - x0) + 1);
  out.threshold = std::max(p.contrast * quantile(reference, 0.9), p.min_difference);
  return out;
}

// from column `from` outward by `step` (-1 left, +1 right): the side. A column whose smoothed
// colour is off the spine (beyond the threshold, with the next one too, or twice as far) is
// past it; the side is where the unsmoothed distance first crosses half its largest value
// about there (the middle of the step to a neighbour, or the edge of a seam's shadow)
std::optional<double> walk_to_side(const Profile& p, int from, int step, int radius, bool& past_reach) {
  const auto n = static_cast<int>(p.columns.size());
  const auto smooth = [&](int i) { return p.distance[static_cast<std::size_t>(i)]; };
  const auto raw = [&](int i) { return p.raw_distance[static_cast<std::size_t>(i)]; };
  const auto usable = [&](int i) { return i >= 0 && i < n && p.columns[static_cast<std::size_t>(i)].inside; };
  int i = from - p.x0 + step;
  for (; usable(i); i += step) {
    const double d = smooth(i);
    if (d <= p.threshold) continue;
    if (!(d > 2.0 * p.threshold || (usable(i + step) && smooth(i + step) > p.threshold))) continue;
    // the window the smoothing spread the side over, from the spine's side of it outward
    int inner = i - step * (radius + 1);
    if ((inner - (from - p.x0)) * step < 0) inner = from - p.x0;
    int outer = i;
    while (usable(outer + step) && std::abs(outer - i) < radius + 3) outer += step;
    double peak = 0.0;
    for (int j = inner; j != outer + step; j += step) peak = std::max(peak, raw(j));
    const double level = 0.5 * peak;
    int k = inner + step;
    while (k != outer && raw(k) < level) k += step;
    const double before = raw(k - step), after = raw(k);
    const double fraction = (level - before) / std::max(after - before, 1e-9);
    return p.x0 + (k - step) + step * std::clamp(fraction, 0.0, 1.0);
  }
  past_reach = i < 0 || i >= n;  // every column of the reach is on the spine
  return std::nullopt;
}

}  // namespace

std::optional<double> SpineSides::width() const {
  if (!left || !right) return std::nullopt;
  return *right - *left;
}

SpineSides measure_spine(const cv::Mat& image, const LabelQuad& label, const SpineParameters& parameters) {
  check(image, parameters);
  const auto& c = label.corners;
  SpineSides sides;
  sides.row = 0.5 * (c[0].y + c[1].y);
  const std::optional<Band> band = spine_band(label, image.rows, parameters);
  if (!band) return sides;
  const double slope = side_slope(label);
  // the label's sides at the row of its top edge's middle
  const double left = c[0].x + (sides.row - c[0].y) * slope, right = c[1].x + (sides.row - c[1].y) * slope;
  const double inset = 0.15 * (right - left);
  int r0 = static_cast<int>(std::ceil(left + inset)), r1 = static_cast<int>(std::floor(right - inset));
  if (r1 < r0) r0 = r1 = static_cast<int>(std::lround(0.5 * (left + right)));
  const int x0 = static_cast<int>(std::floor(left - parameters.reach));
  const int x1 = static_cast<int>(std::ceil(right + parameters.reach));
  const Profile p = profile(image, *band, sides.row, slope, x0, x1, r0, r1, parameters);
  for (int x = r0; x <= r1; ++x) {
    if (!p.columns[static_cast<std::size_t>(x - x0)].inside) return sides;  // the label's own strip leaves the image
  }
  sides.left = walk_to_side(p, r0, -1, parameters.smoothing, sides.left_past_reach);
  sides.right = walk_to_side(p, r1, +1, parameters.smoothing, sides.right_past_reach);
  return sides;
}

}  // namespace librarian::vision

namespace librarian::vision {
namespace {

struct Extent {
  double left = 0.0, right = 0.0, top = 0.0, bottom = 0.0;
};

Extent extent(const LabelQuad& q) {
  Extent e{q.corners[0].x, q.corners[0].x, q.corners[0].y, q.corners[0].y};
  for (const cv::Point2f& c : q.corners) {
    e.left = std::min(e.left, static_cast<double>(c.x));
    e.right = std::max(e.right, static_cast<double>(c.x));
    e.top = std::min(e.top, static_cast<double>(c.y));
    e.bottom = std::max(e.bottom, static_cast<double>(c.y));
  }
  return e;
}

}  // namespace

SpineSides without_sides_past_labels(SpineSides sides, const std::vector<LabelQuad>& labels, std::size_t target,
                                     double reach, double tolerance) {
  if (target >= labels.size()) throw InputError("without_sides_past_labels: the target's index is out of range");
  const Extent t = extent(labels[target]);
  // the nearest other label's edge on either side, among the labels of the target's row
  std::optional<double> right_bound, left_bound;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const Extent o = extent(labels[i]);
    if (i == target || o.bottom < t.top || o.top > t.bottom) continue;
    if (o.left >= t.right && (!right_bound || o.left < *right_bound)) right_bound = o.left;
    if (o.right <= t.left && (!left_bound || o.right > *left_bound)) left_bound = o.right;
  }
  if (right_bound) {
    if (sides.right && *sides.right > *right_bound + tolerance) sides.right.reset();
    if (*right_bound < t.right + reach) sides.right_past_reach = false;
  }
  if (left_bound) {
    if (sides.left && *sides.left < *left_bound - tolerance) sides.left.reset();
    if (*left_bound > t.left - reach) sides.left_past_reach = false;
  }
  return sides;
}

}  // namespace librarian::vision
