#include "librarian/vision/label_segmentation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "librarian/common/error.h"
#include "librarian/common/units.h"

namespace librarian::vision {
namespace {

cv::Mat to_gray(const cv::Mat& image) {
  if (image.empty()) throw InputError("label segmentation: the image is empty");
  if (image.depth() != CV_8U) throw InputError("label segmentation: the image must be 8-bit");
  if (image.channels() == 1) return image;
  cv::Mat gray;
  if (image.channels() == 3) {
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  } else if (image.channels() == 4) {
    cv::cvtColor(image, gray, cv::COLOR_BGRA2GRAY);
  } else {
    throw InputError("label segmentation: images with " + std::to_string(image.channels()) +
                     " channels are not supported");
  }
  return gray;
}

double side_angle(const cv::Point2f& a, const cv::Point2f& b) { return std::atan2(b.y - a.y, b.x - a.x); }

// the smaller angle between two undirected lines, in degrees
double line_difference(double a, double b) {
  double d = std::fmod(std::abs(a - b), units::kPi);
  if (d > units::kPi / 2) d = units::kPi - d;
  return units::degrees(d);
}

// four corners whose opposite sides are parallel: the label shape of assumption 4
bool is_parallelogram(const std::vector<cv::Point>& polygon, double tolerance) {
  if (polygon.size() != 4 || !cv::isContourConvex(polygon)) return false;
  std::array<cv::Point2f, 4> p;
  for (std::size_t i = 0; i < 4; ++i) p[i] = polygon[i];
  const double a0 = side_angle(p[0], p[1]), a1 = side_angle(p[1], p[2]);
  const double a2 = side_angle(p[2], p[3]), a3 = side_angle(p[3], p[0]);
  return line_difference(a0, a2) <= tolerance && line_difference(a1, a3) <= tolerance;
}

}  // namespace

std::array<cv::Point2f, 4> order_corners(const std::array<cv::Point2f, 4>& corners) {
  // A has the smallest x + y, C the largest; B the smallest y - x... in image axes (y down),
  // B is the top-right: largest x - y; D the bottom-left: largest y - x
  std::array<cv::Point2f, 4> ordered{};
  const auto by = [&](auto score) {
    return *std::max_element(corners.begin(), corners.end(),
                             [&](const cv::Point2f& a, const cv::Point2f& b) { return score(a) < score(b); });
  };
  ordered[0] = by([](const cv::Point2f& p) { return -(p.x + p.y); });
  ordered[1] = by([](const cv::Point2f& p) { return p.x - p.y; });
  ordered[2] = by([](const cv::Point2f& p) { return p.x + p.y; });
  ordered[3] = by([](const cv::Point2f& p) { return p.y - p.x; });
  return ordered;
}

double label_width(const LabelQuad& label) {
  return 0.5 * (cv::norm(label.corners[1] - label.corners[0]) + cv::norm(label.corners[2] - label.corners[3]));
}

double label_height(const LabelQuad& label) {
  return 0.5 * (cv::norm(label.corners[3] - label.corners[0]) + cv::norm(label.corners[2] - label.corners[1]));
}

cv::Point2f label_centre(const LabelQuad& label) {
  const auto& c = label.corners;
  return 0.25F * (c[0] + c[1] + c[2] + c[3]);
}

LabelQuad finer_quad(const LabelQuad& label, int factor) {
  if (factor < 1) throw InputError("finer_quad: factor " + std::to_string(factor) + " is below 1");
  // pixel u covers finer pixels factor*u .. factor*u + factor - 1 (hal::finer_intrinsics)
  const float f = static_cast<float>(factor);
  const float shift = 0.5f * static_cast<float>(factor - 1);
  LabelQuad fine = label;
  for (cv::Point2f& corner : fine.corners) corner = cv::Point2f(f * corner.x + shift, f * corner.y + shift);
  fine.area = label.area * factor * factor;
  return fine;
}

namespace {

// what every stage reads: the image's grey levels, which of its pixels are grey enough to be
// label paper, and the method's constants
struct SegmentationInput {
  const SegmentationParameters& parameters;
  cv::Mat gray;        // 8-bit, one channel
  cv::Mat grey_paper;  // 255 where the saturation is at most the limit; empty: no test
  int rows = 0, cols = 0;
  double max_area = 0.0;  // pixels: the largest area a label may have
};

// the papers' vertical intervals of the image
struct Intervals {
  int count = 0;
  std::vector<int> begin;         // each interval's first column, then the image's width
  std::vector<int> lightest_row;  // LR_k
  std::vector<double> lightness;  // L_k: the mean grey of LR_k within the interval
  double lightest = 0.0;          // the largest L_k
  std::vector<bool> seeds;        // whether LR_k seeds labels
};

// the regions traced so far, in a mask one pixel larger than the image each way (floodFill's):
// each region with its own mark (1-254, reused after 254), so that its pixels are found
// without copying the mask; 255 marks the labels found
struct Claims {
  cv::Mat claimed;
  int last_mark = 0;

  int next_mark() { return last_mark = last_mark % 254 + 1; }
  // the pixels within `box` (image coordinates) marked `value`
  cv::Mat region(const cv::Rect& box, int value) const {
    return claimed(cv::Rect(box.x + 1, box.y + 1, box.width, box.height)) == value;
  }
};

// the masks a pass traces: `open`, its pixels above the threshold, and `closed`, the same with
// the text's strokes closed
struct PassMasks {
  cv::Mat open;
  cv::Mat closed;
};

// a region being split into labels (see labels_of)
struct SplitRegion {
  const cv::Mat& open;  // the region's pixels before the closing, of the region's size
  cv::Point origin;     // the region's top-left pixel in the image
  int interval;         // the interval whose row seeded it
  bool cut;             // a side border cuts the region
};

// where the labels found stand, all about as tall and at about one height (the papers'
// assumptions 3 and 5)
struct LabelRow {
  float height = 0.0F;  // the median label's height, pixels
  float top = 0.0F;     // the median top, pixels
  int row = 0;          // the row through the labels' middle, where the later passes seed
  cv::Rect band;        // the rows a label like the others may reach, across the image
};

// --- the image ---

// label paper is white or grey, spines are coloured: the saturation ((max - min) / max of
// B, G, R) tells a grey label from a spine as bright as it, in dim light too
cv::Mat grey_paper_of(const cv::Mat& image, const SegmentationParameters& parameters) {
  cv::Mat grey_paper;
  if (image.channels() == 3 && parameters.saturation_limit > 0.0) {
    std::vector<cv::Mat> channels;
    cv::split(image, channels);
    cv::Mat high = cv::max(cv::max(channels[0], channels[1]), channels[2]);
    cv::Mat low = cv::min(cv::min(channels[0], channels[1]), channels[2]);
    cv::Mat chroma16, high16;
    cv::Mat(high - low).convertTo(chroma16, CV_16U, 100.0);
    high.convertTo(high16, CV_16U, 100.0 * parameters.saturation_limit);
    cv::compare(chroma16, high16, grey_paper, cv::CMP_LE);
  }
  return grey_paper;
}

// per interval: the lightest row LR_k and its mean L_k
Intervals measure_intervals(const cv::Mat& gray, const SegmentationParameters& parameters) {
  const int cols = gray.cols;
  Intervals intervals;
  intervals.count = std::clamp(parameters.intervals, 1, cols);
  const int count = intervals.count;
  std::vector<int>& begin = intervals.begin;
  intervals.lightest_row.resize(static_cast<std::size_t>(count));
  intervals.lightness.assign(static_cast<std::size_t>(count), 0.0);
  begin.resize(static_cast<std::size_t>(count) + 1);
  for (int k = 0; k <= count; ++k) begin[static_cast<std::size_t>(k)] = k * cols / count;
  for (int k = 0; k < count; ++k) {
    const int c0 = begin[static_cast<std::size_t>(k)], c1 = begin[static_cast<std::size_t>(k) + 1];
    if (c1 <= c0) continue;
    cv::Mat row_means;
    cv::reduce(gray.colRange(c0, c1), row_means, 1, cv::REDUCE_AVG, CV_64F);
    cv::Point brightest;
    cv::minMaxLoc(row_means, nullptr, &intervals.lightness[static_cast<std::size_t>(k)], nullptr, &brightest);
    intervals.lightest_row[static_cast<std::size_t>(k)] = brightest.y;
  }
  // an interval without a label has a lightest row of spines only: far darker than the
  // image's lightest. It seeds nothing, and no threshold drops below a share of the lightest
  // (interval_level), so a label crossing into such an interval keeps its shape
  intervals.lightest = *std::max_element(intervals.lightness.begin(), intervals.lightness.end());
  intervals.seeds.resize(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) {
    intervals.seeds[static_cast<std::size_t>(k)] =
        intervals.lightness[static_cast<std::size_t>(k)] >= parameters.seed_fraction * intervals.lightest;
  }
  return intervals;
}

// interval k's threshold at `factor` times its L_k, L_k held at or above a share of the lightest
double interval_level(const Intervals& intervals, int k, double factor, const SegmentationParameters& parameters) {
  const auto i = static_cast<std::size_t>(k);
  return factor * std::max(intervals.lightness[i], parameters.floor_fraction * intervals.lightest);
}

// the pixels above the threshold of their column, `factor` times L_k, interpolated between
// the intervals' centres: a step at an interval's border would cut a label that crosses it
// when the two levels differ
cv::Mat binarise(const SegmentationInput& input, const Intervals& intervals, double factor) {
  const int rows = input.rows, cols = input.cols;
  // gray > level for 8-bit gray is gray > floor(level): one 8-bit compare per pixel
  cv::Mat level(1, cols, CV_8U);
  for (int x = 0; x < cols; ++x) {
    const double position = (x + 0.5) * intervals.count / static_cast<double>(cols) - 0.5;
    const int k0 = std::clamp(static_cast<int>(std::floor(position)), 0, intervals.count - 1);
    const int k1 = std::min(k0 + 1, intervals.count - 1);
    const double t = std::clamp(position - k0, 0.0, 1.0);
    level.at<uchar>(0, x) =
        cv::saturate_cast<uchar>(std::floor((1.0 - t) * interval_level(intervals, k0, factor, input.parameters) +
                                            t * interval_level(intervals, k1, factor, input.parameters)));
  }
  cv::Mat levels, out;
  cv::repeat(level, rows, 1, levels);
  cv::compare(input.gray, levels, out, cv::CMP_GT);
  return out;
}

// the strokes of the printed text closed, so that a narrow label whose text reaches its edges
// stays one region
void close_text(cv::Mat& mask, const SegmentationParameters& parameters) {
  if (parameters.close_text <= 0) return;
  const int size = 2 * parameters.close_text + 1;
  cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_RECT, {size, size}));
}

// whether a region's box is clear of the image's border: one the border cuts is no whole
// label (it enters or leaves the view)
bool whole(const cv::Rect& box, const SegmentationInput& input) {
  return box.x > 0 && box.y > 0 && box.x + box.width < input.cols && box.y + box.height < input.rows;
}

// --- one region ---

// the label a region (a mask whose top-left pixel is at `origin`) outlines, if it is one
std::optional<LabelQuad> shape_of(const cv::Mat& region, cv::Point origin, int interval,
                                  const SegmentationInput& input) {
  const SegmentationParameters& parameters = input.parameters;
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(region, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE, origin);
  if (contours.empty()) return std::nullopt;
  const auto& boundary = *std::max_element(contours.begin(), contours.end(), [](const auto& a, const auto& b) {
    return cv::contourArea(a) < cv::contourArea(b);
  });
  const double area = cv::contourArea(boundary);
  if (area < parameters.min_area || area > input.max_area) return std::nullopt;
  // curvature analysis: the boundary reduced to its corners must be a parallelogram
  std::vector<cv::Point> polygon;
  cv::approxPolyDP(boundary, polygon, parameters.approximation * cv::arcLength(boundary, true), true);
  if (!is_parallelogram(polygon, parameters.parallel_tolerance)) return std::nullopt;
  std::array<cv::Point2f, 4> corners;
  for (std::size_t i = 0; i < 4; ++i) corners[i] = polygon[i];
  LabelQuad label{order_corners(corners), area, interval};
  const double width = cv::norm(label.corners[1] - label.corners[0]),
               height = cv::norm(label.corners[3] - label.corners[0]);
  if (height <= 0.0 || width / height < parameters.min_aspect) return std::nullopt;
  return label;
}

// two labels side by side on neighbouring spines, joined by the closing across the dark line
// between them: the column of the region, away from its sides, that is darkest from top to
// bottom before the closing, where it splits (-1: none)
int gap_column(const cv::Mat& region, const cv::Mat& open, const SegmentationParameters& parameters) {
  if (parameters.split_fraction <= 0.0 || region.cols < 8) return -1;
  int best = -1;
  double darkest = parameters.split_fraction;
  // the line between two labels is dark at their top and bottom too, where labels print
  // no text: a column through the text is not
  const int band = std::max(1, region.rows / 8);
  for (int x = region.cols / 5; x < region.cols - region.cols / 5; ++x) {
    int inside = 0, white = 0, ends = 0, ends_white = 0;
    for (int y = 0; y < region.rows; ++y) {
      if (region.at<uchar>(y, x) == 0) continue;
      ++inside;
      const bool paper = open.at<uchar>(y, x) != 0;
      white += paper ? 1 : 0;
      if (y < band || y >= region.rows - band) {
        ++ends;
        ends_white += paper ? 1 : 0;
      }
    }
    if (inside < region.rows / 2 || ends == 0) continue;
    const double share = static_cast<double>(white) / inside;
    if (share < darkest && static_cast<double>(ends_white) / ends < parameters.split_fraction) {
      darkest = share;
      best = x;
    }
  }
  return best;
}

// a region's own extent (a part of a split keeps its parent's size): its filled rows, their
// spans summed, and its first and last filled columns
struct RowExtent {
  int filled_rows = 0;
  int span = 0;
  int first = 0;
  int last = -1;
};

RowExtent row_extent(const cv::Mat& region) {
  int filled_rows = 0, span = 0, first = region.cols, last = -1;
  for (int y = 0; y < region.rows; ++y) {
    const uchar* row = region.ptr<uchar>(y);
    int left = -1, right = -1;
    for (int x = 0; x < region.cols; ++x) {
      if (row[x] == 0) continue;
      if (left < 0) left = x;
      right = x;
    }
    if (left < 0) continue;
    ++filled_rows;
    span += right - left + 1;
    first = std::min(first, left);
    last = std::max(last, right);
  }
  return {filled_rows, span, first, last};
}

// each column's paper: the upper quartile of its grey within the region (the text is dark);
// -1 for a column with too few of the region's pixels to tell
std::vector<int> column_paper(const cv::Mat& region, const cv::Mat& grey, const RowExtent& extent) {
  std::vector<int> paper(static_cast<std::size_t>(region.cols), -1);
  std::vector<uchar> values;
  for (int x = extent.first; x <= extent.last; ++x) {
    values.clear();
    for (int y = 0; y < region.rows; ++y) {
      if (region.at<uchar>(y, x) != 0) values.push_back(grey.at<uchar>(y, x));
    }
    if (static_cast<int>(values.size()) < std::max(extent.filled_rows / 2, 1)) continue;
    const auto quartile = values.begin() + static_cast<std::ptrdiff_t>(3 * values.size() / 4);
    std::nth_element(values.begin(), quartile, values.end());
    paper[static_cast<std::size_t>(x)] = *quartile;
  }
  return paper;
}

// whether the paper of columns [from, to) is one flat level, and that level (`mean`)
bool flat_level(const std::vector<int>& paper, int from, int to, double flat_fraction, double& mean) {
  int low = 255, high = 0, sum = 0;
  for (int x = from; x < to; ++x) {
    const int v = paper[static_cast<std::size_t>(x)];
    if (v < 0) return false;
    low = std::min(low, v);
    high = std::max(high, v);
    sum += v;
  }
  mean = static_cast<double>(sum) / (to - from);
  return high - low <= std::max(2.0, flat_fraction * mean);
}

// the largest step between flat levels, 4 columns each side, away from the region's sides;
// between them up to 4 columns where one paper meets the other (too sparse to tell, or of a
// grey between, where the seam is soft), and the split is in their middle (-1: none)
int paper_step(const std::vector<int>& paper, const RowExtent& extent, const SegmentationParameters& parameters) {
  const int first = extent.first, last = extent.last;
  constexpr int kSide = 4, kSeam = 4;
  int best = -1;
  double largest = 0.0;
  const int margin = std::max((last - first + 1) / 5, kSide);
  for (int x = first + margin; x <= last + 1 - margin; ++x) {
    // x: the first column right of the left level
    double left = 0.0;
    if (!flat_level(paper, x - kSide, x, parameters.flat_fraction, left)) continue;
    for (int right_from = x; right_from <= x + kSeam && right_from + kSide <= last + 1; ++right_from) {
      double right = 0.0;
      if (!flat_level(paper, right_from, right_from + kSide, parameters.flat_fraction, right)) continue;
      const double step = std::abs(left - right);
      if (step >= parameters.step_fraction * std::max(left, right) && step > largest) {
        largest = step;
        best = (x + right_from) / 2;
      }
      break;
    }
  }
  return best;
}

// two touching labels with no dark line between them (pressed books, labels as wide as their
// spines) join in one region wider than a label may be; their papers still differ in grey
// (age, print, light), and the column where one flat level steps to the other splits them
// (-1: none). A narrower region is one label, whatever steps its paper shows (a shadow's edge)
int step_column(const cv::Mat& region, cv::Point origin, const SegmentationInput& input) {
  const SegmentationParameters& parameters = input.parameters;
  if (parameters.step_fraction <= 0.0) return -1;
  // the region's rows' mean span, which a tilt does not widen, against its height
  const RowExtent extent = row_extent(region);
  if (extent.filled_rows < 8 || extent.last - extent.first < 16 ||
      extent.span < parameters.max_label_aspect * extent.filled_rows * extent.filled_rows) {
    return -1;
  }
  const std::vector<int> paper = column_paper(region, input.gray(cv::Rect(origin, region.size())), extent);
  return paper_step(paper, extent, parameters);
}

std::vector<LabelQuad> split_labels(const cv::Mat& part, int depth, const SplitRegion& region,
                                    const SegmentationInput& input);

// the labels of `part` cut at `column`, each half split again while `depth` allows; none unless
// both halves are labels (one, where the cut is at a step, or the border cuts the region)
// (`stepped`: split where the paper's grey steps; there a part may be a sliver of the
// neighbour's label, too small to pass for one, and the other is kept alone)
std::vector<LabelQuad> halves_of(const cv::Mat& part, int column, bool stepped, int depth, const SplitRegion& region,
                                 const SegmentationInput& input) {
  cv::Mat left = part.clone();
  if (stepped) {
    // a step may lie under the text: its holes, cut open, would notch both halves
    std::vector<std::vector<cv::Point>> outline;
    cv::findContours(part, outline, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    cv::drawContours(left, outline, -1, cv::Scalar(255), cv::FILLED);
  }
  cv::Mat right = left.clone();
  left.colRange(column, left.cols).setTo(0);
  right.colRange(0, column + 1).setTo(0);
  std::vector<LabelQuad> a, b;
  if (depth > 0) {
    a = split_labels(left, depth - 1, region, input);
    b = split_labels(right, depth - 1, region, input);
  } else {
    if (auto label = shape_of(left, region.origin, region.interval, input)) a.push_back(*label);
    if (auto label = shape_of(right, region.origin, region.interval, input)) b.push_back(*label);
  }
  if (stepped || region.cut ? a.empty() && b.empty() : a.empty() || b.empty()) return std::vector<LabelQuad>{};
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// `part` of a region as one label, or as the labels it joins: split at a dark column, else at
// a step in its paper's grey, each half split again while `depth` allows
std::vector<LabelQuad> split_labels(const cv::Mat& part, int depth, const SplitRegion& region,
                                    const SegmentationInput& input) {
  if (const int gap = gap_column(part, region.open, input.parameters); gap > 0) {
    if (std::vector<LabelQuad> found = halves_of(part, gap, false, depth, region, input); !found.empty()) return found;
  }
  if (const int step = step_column(part, region.origin, input); step > 0) {
    if (std::vector<LabelQuad> found = halves_of(part, step, true, depth, region, input); !found.empty()) return found;
  }
  std::vector<LabelQuad> found;
  if (auto label = shape_of(part, region.origin, region.interval, input)) found.push_back(*label);
  return found;
}

// a region as one label, or as the labels it joins (each part may be split once more). Where
// a side border cuts the region (`region.cut`), one part of a split at a dark column may be
// a label the border cuts, whatever its shape, and the other is kept alone
std::vector<LabelQuad> labels_of(const cv::Mat& pixels, const SplitRegion& region, const SegmentationInput& input) {
  return split_labels(pixels, 1, region, input);
}

// the region of `mask` grown from `seed`, marked `value` in `claims` (its box in `box`), as the
// labels it holds; `open`: the pass's mask before the closing
std::vector<LabelQuad> trace(const cv::Mat& mask, const cv::Mat& open, cv::Point seed, int interval, cv::Rect& box,
                             int value, Claims& claims, const SegmentationInput& input) {
  cv::floodFill(mask, claims.claimed, seed, 255, &box, 0, 0, 4 | cv::FLOODFILL_MASK_ONLY | (value << 8));
  // a region the border cuts is no whole label, but one that only the left or right border
  // cuts may join one to the label the border cuts (labels side by side, joined across the
  // line between them, as a sweep brings them in): of its parts, those clear of the border
  // are labels. Regions the top or bottom border cuts (shelf boards, spines) are not split:
  // they are most of the cut ones, and a label beside one would be cut too.
  const bool cut = !whole(box, input);
  const bool clear_of_top_and_bottom = box.y > 0 && box.y + box.height < input.rows;
  if ((cut && !clear_of_top_and_bottom) || box.area() < input.parameters.min_area) return std::vector<LabelQuad>{};
  const cv::Mat region_open = open(box);
  std::vector<LabelQuad> found = labels_of(claims.region(box, value), {region_open, box.tl(), interval, cut}, input);
  if (cut) {
    std::erase_if(found, [&](const LabelQuad& label) {
      return !whole(cv::boundingRect(std::vector<cv::Point2f>(label.corners.begin(), label.corners.end())), input);
    });
  }
  return found;
}

// --- a region that is no label, binarised again ---

// the pixels of `region` (a mask of `box`) that stand out at a share of its own brightest
// pixel (and are grey, in colour images): in `strict_open` as they are, in `strict` with the
// text closed within the region and its holes; false (and `strict_open` untouched) where they
// could hold no label
bool bright_parts(const cv::Mat& region, const cv::Rect& box, const SegmentationInput& input, cv::Mat& strict,
                  cv::Mat& strict_open) {
  const SegmentationParameters& parameters = input.parameters;
  double paper = 0.0;
  cv::minMaxLoc(input.gray(box), nullptr, &paper, nullptr, nullptr, region);
  strict = (input.gray(box) >= parameters.refine_factor * paper) & region;
  if (!input.grey_paper.empty()) strict &= input.grey_paper(box);
  // what stands out lies, once closed, within its bounding box grown by the closing's
  // reach: a box too small for a label (most often none at all, a coloured spine or a
  // shelf board, or the one brightest pixel) holds none, and the closing and the outline
  // below would only cost time
  const int closing_reach = std::max(3 * parameters.close_text, 0);
  const cv::Rect bright = cv::boundingRect(strict);
  const cv::Rect grown(bright.x - closing_reach, bright.y - closing_reach, bright.width + 2 * closing_reach,
                       bright.height + 2 * closing_reach);
  if (bright.empty() || (grown & cv::Rect(0, 0, box.width, box.height)).area() < parameters.min_area) return false;
  strict_open = strict.clone();
  if (parameters.close_text > 0) {
    // the text cuts a dim label's paper into pieces at this threshold: a wider closing
    // joins them again
    const int size = 6 * parameters.close_text + 1;
    cv::morphologyEx(strict, strict, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_RECT, {size, size}));
    // within the region and its holes (the text of the labels inside it)
    cv::Mat filled = cv::Mat::zeros(region.size(), CV_8U);
    std::vector<std::vector<cv::Point>> outline;
    cv::findContours(region, outline, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    cv::drawContours(filled, outline, -1, cv::Scalar(255), cv::FILLED);
    strict &= filled;
  }
  return true;
}

// the labels of the parts of `strict` (a mask of `box`'s size) clear of the border, each
// part traced in a mask of its own; the loose region stays claimed
std::vector<LabelQuad> labels_of_parts(const cv::Mat& strict, const cv::Mat& strict_open, const cv::Rect& box,
                                       int interval, const SegmentationInput& input) {
  std::vector<LabelQuad> labels;
  cv::Mat part_claimed(box.height + 2, box.width + 2, CV_8U, cv::Scalar(0));
  for (int y = 0; y < strict.rows; ++y) {
    const uchar* bright = strict.ptr<uchar>(y);
    const uchar* traced = part_claimed.ptr<uchar>(y + 1) + 1;  // the mask has a pixel of border
    for (int x = 0; x < strict.cols; ++x) {
      if (bright[x] == 0 || traced[x] != 0) continue;
      cv::Rect part;
      cv::floodFill(strict, part_claimed, {x, y}, 255, &part, 0, 0, 4 | cv::FLOODFILL_MASK_ONLY | (255 << 8));
      const cv::Rect global = part + box.tl();
      // this part's pixels, then marked as done (255 would match the next part too)
      cv::Mat part_mask = part_claimed(cv::Rect(part.x + 1, part.y + 1, part.width, part.height));
      const cv::Mat piece = part_mask == 255;
      part_mask.setTo(254, piece);
      if (!whole(global, input)) continue;
      const cv::Mat part_open = strict_open(part);
      const std::vector<LabelQuad> found = labels_of(piece, {part_open, global.tl(), interval, false}, input);
      labels.insert(labels.end(), found.begin(), found.end());
    }
  }
  return labels;
}

// the region was no label: a label on a light spine merges with it. The region marked
// `value` within `box`, binarised again at a share of its own brightest pixel, as the labels
// of what stands out
std::vector<LabelQuad> refined_labels(const cv::Rect& box, int value, int interval, const Claims& claims,
                                      const SegmentationInput& input) {
  const cv::Mat region = claims.region(box, value);
  cv::Mat strict, strict_open;
  if (!bright_parts(region, box, input, strict, strict_open)) return {};
  return labels_of_parts(strict, strict_open, box, interval, input);
}

// --- the passes ---

// the labels of the regions seeded in `mask`, appended to `labels`: each new pixel along a
// seed row starts a region (`label_row` < 0: each interval's lightest row, where it seeds;
// else that row everywhere). `open`: the pass's mask before the closing; `refine`: a region
// that is no label is binarised again (refined_labels); `columns`, when not empty: only the
// columns where it is nonzero seed
void seed_labels(const cv::Mat& mask, const cv::Mat& open, int label_row, bool refine,
                 const std::vector<uchar>& columns, const Intervals& intervals, const SegmentationInput& input,
                 Claims& claims, std::vector<LabelQuad>& labels) {
  const SegmentationParameters& parameters = input.parameters;
  for (int k = 0; k < intervals.count; ++k) {
    if (label_row < 0 && !intervals.seeds[static_cast<std::size_t>(k)]) continue;
    const int row = label_row >= 0 ? label_row : intervals.lightest_row[static_cast<std::size_t>(k)];
    for (int col = intervals.begin[static_cast<std::size_t>(k)]; col < intervals.begin[static_cast<std::size_t>(k) + 1];
         ++col) {
      if (!columns.empty() && columns[static_cast<std::size_t>(col)] == 0) continue;
      if (mask.at<uchar>(row, col) == 0 || claims.claimed.at<uchar>(row + 1, col + 1) != 0) continue;
      cv::Rect box;
      const int value = claims.next_mark();
      if (const std::vector<LabelQuad> found = trace(mask, open, {col, row}, k, box, value, claims, input);
          !found.empty()) {
        labels.insert(labels.end(), found.begin(), found.end());
        continue;
      }
      // a region whose box is smaller than a label holds none, nor do its parts
      if (!refine || parameters.refine_factor <= 0.0 || box.area() < parameters.min_area) continue;
      const std::vector<LabelQuad> refined = refined_labels(box, value, k, claims, input);
      labels.insert(labels.end(), refined.begin(), refined.end());
    }
  }
}

// the median height and top of the labels found, and the rows where the later passes look
LabelRow label_row_of(const std::vector<LabelQuad>& labels, const SegmentationInput& input) {
  std::vector<float> heights, tops;
  for (const LabelQuad& label : labels) {
    heights.push_back(0.5F * (label.corners[3].y - label.corners[0].y + label.corners[2].y - label.corners[1].y));
    tops.push_back(0.5F * (label.corners[0].y + label.corners[1].y));
  }
  std::nth_element(heights.begin(), heights.begin() + static_cast<std::ptrdiff_t>(heights.size() / 2), heights.end());
  std::nth_element(tops.begin(), tops.begin() + static_cast<std::ptrdiff_t>(tops.size() / 2), tops.end());
  LabelRow row;
  row.height = heights[heights.size() / 2];
  row.top = tops[tops.size() / 2];
  const float height = row.height, top = row.top;
  // seeded along the row through the middle of the labels found, which crosses the dim
  // ones too where an interval's lightest row runs along a shelf board instead
  row.row = std::clamp(static_cast<int>(top + height / 2), 0, input.rows - 1);
  // the labels' row: as far as a label like the others may reach
  const int y0 = std::clamp(static_cast<int>(top - 0.4F * height), 0, input.rows - 1);
  const int y1 = std::clamp(static_cast<int>(top + 1.4F * height), y0 + 1, input.rows);
  row.band = cv::Rect(0, y0, input.cols, y1 - y0);
  return row;
}

// whether a label is about as tall as the others and stands at their height
bool like_the_others(const LabelQuad& label, const LabelRow& row) {
  const float height = row.height, top = row.top;
  const float h = 0.5F * (label.corners[3].y - label.corners[0].y + label.corners[2].y - label.corners[1].y);
  const float t = 0.5F * (label.corners[0].y + label.corners[1].y);
  return h > 0.75F * height && h < 1.35F * height && std::abs(t - top) < 0.35F * height;
}

// the labels from index `from` on that are not like the others dropped
void keep_like_the_others(std::vector<LabelQuad>& labels, std::size_t from, const LabelRow& row) {
  labels.erase(std::remove_if(labels.begin() + static_cast<std::ptrdiff_t>(from), labels.end(),
                              [&](const LabelQuad& label) { return !like_the_others(label, row); }),
               labels.end());
}

// what the earlier passes claimed and rejected may hold dim labels (a region that ran from a
// shelf board into them): the marks of the image rows `cleared` are cleared (the passes trace
// nowhere else), and only the labels found stay claimed
void claim_labels(cv::Mat& claimed, cv::Range cleared, const std::vector<LabelQuad>& labels) {
  claimed.rowRange(cleared.start, cleared.end + 2).setTo(0);
  for (const LabelQuad& label : labels) {
    std::vector<cv::Point> polygon;
    for (const cv::Point2f& c : label.corners)
      polygon.emplace_back(static_cast<int>(std::lround(c.x)) + 1, static_cast<int>(std::lround(c.y)) + 1);
    cv::fillConvexPoly(claimed, polygon, cv::Scalar(255));
    cv::polylines(claimed, polygon, true, cv::Scalar(255), 3);
  }
}

// the second pass: labels on aged, greyer paper fall under the threshold that white labels
// set; a lower threshold finds them among what is not claimed yet, seeded along the labels'
// row, and keeps only those like the others. Leaves its masks in `masks`
void dark_label_pass(const SegmentationInput& input, const Intervals& intervals, const LabelRow& row, PassMasks& masks,
                     Claims& claims, std::vector<LabelQuad>& labels) {
  const SegmentationParameters& parameters = input.parameters;
  const std::size_t first_pass = labels.size();
  claim_labels(claims.claimed, cv::Range(0, input.rows), labels);
  masks.open = binarise(input, intervals, parameters.threshold_factor * parameters.dark_label_factor);
  // one buffer for the closed mask of both later passes (fresh pages cost more than clearing
  // them)
  masks.open.copyTo(masks.closed);
  close_text(masks.closed, parameters);
  seed_labels(masks.closed, masks.open, row.row, true, {}, intervals, input, claims, labels);
  keep_like_the_others(labels, first_pass, row);
}

// the columns where the third pass searches
struct SearchColumns {
  std::vector<uchar> free;                   // nonzero: no label found covers the column
  std::vector<std::pair<int, int>> windows;  // [first, end) column ranges searched
};

// the columns no label found covers, in runs at least as wide as a label may be, and the
// windows searched: each free run and the margin beside it, up to the labels found (whose
// outlines stay claimed), merged where they touch
SearchColumns search_columns(const std::vector<LabelQuad>& labels, const LabelRow& row,
                             const SegmentationInput& input) {
  const int cols = input.cols;
  SearchColumns search;
  std::vector<uchar>& free = search.free;
  std::vector<std::pair<int, int>>& windows = search.windows;
  free.assign(static_cast<std::size_t>(cols), 1);
  for (const LabelQuad& label : labels) {
    const int x0 =
        std::clamp(static_cast<int>(std::floor(std::min(label.corners[0].x, label.corners[3].x))) - 1, 0, cols);
    const int x1 =
        std::clamp(static_cast<int>(std::ceil(std::max(label.corners[1].x, label.corners[2].x))) + 2, 0, cols);
    std::fill(free.begin() + x0, free.begin() + x1, uchar{0});
  }
  const int narrowest = std::max(2, static_cast<int>(input.parameters.min_aspect * row.height));
  for (int x0 = 0; x0 < cols;) {
    if (free[static_cast<std::size_t>(x0)] == 0) {
      ++x0;
      continue;
    }
    int x1 = x0;
    while (x1 < cols && free[static_cast<std::size_t>(x1)] != 0) ++x1;
    if (x1 - x0 < narrowest) {
      std::fill(free.begin() + x0, free.begin() + x1, uchar{0});
    } else {
      const int a = std::max(0, x0 - 2), b = std::min(cols, x1 + 2);
      if (!windows.empty() && a <= windows.back().second) {
        windows.back().second = b;
      } else {
        windows.emplace_back(a, b);
      }
    }
    x0 = x1;
  }
  return search;
}

// per column of the windows, what the spine above and below the labels' row says
struct SpineLevels {
  std::vector<uchar> level;     // the darker strip's mean brightness times local_contrast (255: not searched)
  std::vector<uchar> coloured;  // 255 where the spine is mostly not grey, in both strips
  std::vector<uchar> searched;  // nonzero in the windows
};

// the rows [first, end) of a strip, within the image
std::pair<int, int> strip_rows(float from, float to, int rows) {
  return std::pair<int, int>(std::clamp(static_cast<int>(from), 0, rows), std::clamp(static_cast<int>(to), 0, rows));
}

// the spine's level and colour in each column of the windows, from the strips of rows
// `strips` above and below the labels
SpineLevels spine_levels(const std::array<std::pair<int, int>, 2>& strips,
                         const std::vector<std::pair<int, int>>& windows, const SegmentationInput& input) {
  const int cols = input.cols;
  const cv::Mat& gray = input.gray;
  const cv::Mat& grey_paper = input.grey_paper;
  SpineLevels levels;
  std::vector<uchar>& level = levels.level;
  std::vector<uchar>& coloured = levels.coloured;
  std::vector<uchar>& searched = levels.searched;
  level.assign(static_cast<std::size_t>(cols), 255);
  coloured.assign(static_cast<std::size_t>(cols), 0);
  searched.assign(static_cast<std::size_t>(cols), 0);
  for (const auto& [wx0, wx1] : windows) std::fill(searched.begin() + wx0, searched.begin() + wx1, uchar{1});
  std::vector<float> spine(static_cast<std::size_t>(cols), std::numeric_limits<float>::infinity());
  std::vector<float> grey_share(static_cast<std::size_t>(cols), -1.0F);
  std::vector<int> sum(static_cast<std::size_t>(cols)), grey(static_cast<std::size_t>(cols));
  for (const auto& [r0, r1] : strips) {
    if (r1 <= r0) continue;
    std::fill(sum.begin(), sum.end(), 0);
    std::fill(grey.begin(), grey.end(), 0);
    for (int y = r0; y < r1; ++y) {
      const uchar* g = gray.ptr<uchar>(y);
      const uchar* paper_row = grey_paper.empty() ? nullptr : grey_paper.ptr<uchar>(y);
      for (const auto& [wx0, wx1] : windows) {
        for (int x = wx0; x < wx1; ++x) {
          sum[static_cast<std::size_t>(x)] += g[x];
          if (paper_row != nullptr) grey[static_cast<std::size_t>(x)] += paper_row[x] != 0 ? 1 : 0;
        }
      }
    }
    const auto n = static_cast<float>(r1 - r0);
    for (const auto& [wx0, wx1] : windows) {
      for (int x = wx0; x < wx1; ++x) {
        const auto c = static_cast<std::size_t>(x);
        spine[c] = std::min(spine[c], static_cast<float>(sum[c]) / n);
        grey_share[c] = std::max(grey_share[c], static_cast<float>(grey[c]) / n);
      }
    }
  }
  for (const auto& [wx0, wx1] : windows) {
    for (int x = wx0; x < wx1; ++x) {
      const auto c = static_cast<std::size_t>(x);
      level[c] = cv::saturate_cast<uchar>(static_cast<float>(input.parameters.local_contrast) * spine[c] + 1.0F);
      coloured[c] = !grey_paper.empty() && grey_share[c] < 0.5F ? 255 : 0;
    }
  }
  return levels;
}

// whether pixel x of the grey row `g` (`paper_row`: its grey-paper row, null in grey images)
// is paper to the third pass (see row_shows_paper)
bool is_paper(const uchar* g, const uchar* paper_row, int x, const SpineLevels& spine, int lit) {
  const auto c = static_cast<std::size_t>(x);
  const bool stands_out = g[x] > spine.level[c] || (spine.coloured[c] != 0 && g[x] > lit);
  return stands_out && (paper_row == nullptr || paper_row[x] != 0);
}

// whether the labels' row shows paper near a free column of the windows: with none there (the
// closing reaches a pixel either side), nothing can start a region. Paper: brighter than its
// spine, or on a coloured spine any grey pixel brighter than `lit` (not in shadow: grey paper
// stands out there by its colour alone, as bright as the spine as it may be); grey in colour
// images
bool row_shows_paper(const LabelRow& row, const SearchColumns& search, const SpineLevels& spine, int lit,
                     const SegmentationInput& input) {
  const int cols = input.cols;
  const cv::Rect& band = row.band;
  const std::vector<uchar>& free = search.free;
  bool seeded = false;
  const int reach = std::max(input.parameters.close_text, 0);
  for (int y = std::max(band.y, row.row - reach); !seeded && y <= std::min(band.y + band.height - 1, row.row + reach);
       ++y) {
    const uchar* g = input.gray.ptr<uchar>(y);
    const uchar* paper_row = input.grey_paper.empty() ? nullptr : input.grey_paper.ptr<uchar>(y);
    for (int x = 0; x < cols && !seeded; ++x) {
      bool near_free = false;
      for (int d = -reach; d <= reach && !near_free; ++d) {
        near_free = x + d >= 0 && x + d < cols && free[static_cast<std::size_t>(x + d)] != 0;
      }
      seeded = near_free && spine.searched[static_cast<std::size_t>(x)] != 0 && is_paper(g, paper_row, x, spine, lit);
    }
  }
  return seeded;
}

// per-column values as a one-row 8-bit image over them (no copy)
cv::Mat as_row(const std::vector<uchar>& values) { return cv::Mat(values, false).reshape(1, 1); }

// the third pass's masks over the labels' row (paper as row_shows_paper says; the level of a
// column not searched is 255, which no pixel exceeds), cleared in the rows beside it that the
// closing reads and the tracing could step into, [cleared.start, cleared.end); they are read
// nowhere else
void paper_masks(const LabelRow& row, const SearchColumns& search, const SpineLevels& spine, int lit, cv::Range cleared,
                 const SegmentationInput& input, PassMasks& masks) {
  const cv::Rect& band = row.band;
  const int cols = input.cols;
  cv::Mat levels, brighter;
  cv::repeat(as_row(spine.level), band.height, 1, levels);
  cv::compare(input.gray(band), levels, brighter, cv::CMP_GT);
  if (!input.grey_paper.empty()) {
    cv::Mat coloured_band, lit_band;
    cv::repeat(as_row(spine.coloured), band.height, 1, coloured_band);
    cv::compare(input.gray(band), lit, lit_band, cv::CMP_GT);
    brighter |= coloured_band & lit_band;
    brighter &= input.grey_paper(band);
  }
  masks.closed.create(input.rows, cols, CV_8U);
  for (cv::Mat* mask : {&masks.open, &masks.closed}) {
    mask->rowRange(cleared.start, band.y).setTo(0);
    mask->rowRange(band.y + band.height, cleared.end).setTo(0);
    brighter.copyTo((*mask)(band));
  }
  // the text closed within the windows' span of the row
  cv::Mat span = masks.closed(cv::Rect(search.windows.front().first, band.y,
                                       search.windows.back().second - search.windows.front().first, band.height));
  close_text(span, input.parameters);
}

// the third pass: a label no brighter than the labels' threshold anywhere (aged paper in dim
// light, on a dark spine) is still brighter than its own spine, which shows above and below
// it. Over the labels' row only, each pixel is compared with the darker of the spine's mean
// brightness in its column a little above and a little below the labels. It looks only where
// the earlier passes found no label, so it adds labels and never changes those they found
void local_contrast_pass(const SegmentationInput& input, const Intervals& intervals, const LabelRow& row,
                         PassMasks& masks, Claims& claims, std::vector<LabelQuad>& labels) {
  const SearchColumns search = search_columns(labels, row, input);
  // the strips above and below the labels, where their spines show. Both must be in view
  // (half of each at least): with one, the image's border or the shelf board would be
  // the only reference, and the darker of the two guards against a bright one
  const float height = row.height, top = row.top;
  const float above_from = top - 0.45F * height, above_to = top - 0.1F * height;
  const float below_from = top + 1.1F * height, below_to = top + 1.45F * height;
  const bool both_strips =
      above_from + above_to >= 0.0F && below_from + below_to <= 2.0F * static_cast<float>(input.rows);
  const std::size_t second_pass = labels.size();
  if (search.windows.empty() || !both_strips) return;
  const std::array<std::pair<int, int>, 2> strips = {strip_rows(above_from, above_to, input.rows),
                                                     strip_rows(below_from, below_to, input.rows)};
  const SpineLevels spine = spine_levels(strips, search.windows, input);
  const int lit = static_cast<int>(std::floor(input.parameters.paper_floor * intervals.lightest));
  // it seeds along the labels' row only: with no paper there, the pass is done
  if (!row_shows_paper(row, search, spine, lit, input)) return;
  const int reach = std::max(input.parameters.close_text, 0);
  const cv::Rect& band = row.band;
  const cv::Range cleared(std::max(0, band.y - reach - 1), std::min(input.rows, band.y + band.height + reach + 1));
  paper_masks(row, search, spine, lit, cleared, input, masks);
  claim_labels(claims.claimed, cleared, labels);
  // its masks keep grey paper brighter than its spine already: a region that is no label
  // here is none, and binarising it again would only cost time
  seed_labels(masks.closed, masks.open, row.row, false, search.free, intervals, input, claims, labels);
  keep_like_the_others(labels, second_pass, row);
}

}  // namespace

std::vector<LabelQuad> segment_labels(const cv::Mat& image, const SegmentationParameters& parameters) {
  const cv::Mat gray = to_gray(image);
  const SegmentationInput input{parameters, gray,      grey_paper_of(image, parameters),
                                gray.rows,  gray.cols, parameters.max_area_fraction * gray.rows * gray.cols};
  const Intervals intervals = measure_intervals(input.gray, parameters);
  // the first pass: the papers' local thresholds, 3/4 L_k, seeded along the lightest rows
  PassMasks masks;
  masks.open = binarise(input, intervals, parameters.threshold_factor);
  cv::Mat binary = masks.open.clone();
  close_text(binary, parameters);
  Claims claims{cv::Mat(input.rows + 2, input.cols + 2, CV_8U, cv::Scalar(0))};
  std::vector<LabelQuad> labels;
  seed_labels(binary, masks.open, -1, true, {}, intervals, input, claims, labels);
  // the later passes look where the labels found stand
  if ((parameters.dark_label_factor > 0.0 || parameters.local_contrast > 1.0) && !labels.empty()) {
    const LabelRow row = label_row_of(labels, input);
    if (parameters.dark_label_factor > 0.0) dark_label_pass(input, intervals, row, masks, claims, labels);
    if (parameters.local_contrast > 1.0) local_contrast_pass(input, intervals, row, masks, claims, labels);
  }
  std::sort(labels.begin(), labels.end(),
            [](const LabelQuad& a, const LabelQuad& b) { return a.corners[0].x < b.corners[0].x; });
  return labels;
}

}  // namespace librarian::vision
