#include "librarian/vision/label_segmentation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <opencv2/imgproc.hpp>

#include "librarian/common/error.h"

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
    throw InputError("label segmentation: images with " + std::to_string(image.channels()) + " channels are not supported");
  }
  return gray;
}

double side_angle(const cv::Point2f& a, const cv::Point2f& b) { return std::atan2(b.y - a.y, b.x - a.x); }

// the smaller angle between two undirected lines, in degrees
double line_difference(double a, double b) {
  double d = std::fmod(std::abs(a - b), M_PI);
  if (d > M_PI / 2) d = M_PI - d;
  return d * 180.0 / M_PI;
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

std::vector<LabelQuad> segment_labels(const cv::Mat& image, const SegmentationParameters& parameters) {
  const cv::Mat gray = to_gray(image);
  // label paper is white or grey, spines are coloured: the saturation ((max - min) / max of
  // B, G, R) tells a grey label from a spine as bright as it, in dim light too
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
  const int rows = gray.rows, cols = gray.cols;
  const int intervals = std::clamp(parameters.intervals, 1, cols);

  // per interval: the lightest row LR_k, its mean L_k, and the local threshold 3/4 L_k
  std::vector<int> lightest_row(static_cast<std::size_t>(intervals));
  std::vector<double> lightness(static_cast<std::size_t>(intervals), 0.0);
  std::vector<int> begin(static_cast<std::size_t>(intervals) + 1);
  for (int k = 0; k <= intervals; ++k) begin[static_cast<std::size_t>(k)] = k * cols / intervals;
  for (int k = 0; k < intervals; ++k) {
    const int c0 = begin[static_cast<std::size_t>(k)], c1 = begin[static_cast<std::size_t>(k) + 1];
    if (c1 <= c0) continue;
    cv::Mat row_means;
    cv::reduce(gray.colRange(c0, c1), row_means, 1, cv::REDUCE_AVG, CV_64F);
    cv::Point brightest;
    cv::minMaxLoc(row_means, nullptr, &lightness[static_cast<std::size_t>(k)], nullptr, &brightest);
    lightest_row[static_cast<std::size_t>(k)] = brightest.y;
  }
  // an interval without a label has a lightest row of spines only: far darker than the
  // image's lightest. It seeds nothing, and no threshold drops below a share of the lightest,
  // so a label crossing into such an interval keeps its shape
  const double lightest = *std::max_element(lightness.begin(), lightness.end());
  std::vector<bool> seeds(static_cast<std::size_t>(intervals));
  for (int k = 0; k < intervals; ++k) {
    seeds[static_cast<std::size_t>(k)] = lightness[static_cast<std::size_t>(k)] >= parameters.seed_fraction * lightest;
  }
  // the threshold of each column, interpolated between the intervals' centres: a step at an
  // interval's border would cut a label that crosses it when the two levels differ
  const auto binarise = [&](double factor) {
    // gray > level for 8-bit gray is gray > floor(level): one 8-bit compare per pixel
    cv::Mat level(1, cols, CV_8U);
    const auto level_of = [&](int k) {
      const auto i = static_cast<std::size_t>(k);
      return factor * std::max(lightness[i], parameters.floor_fraction * lightest);
    };
    for (int x = 0; x < cols; ++x) {
      const double position = (x + 0.5) * intervals / static_cast<double>(cols) - 0.5;
      const int k0 = std::clamp(static_cast<int>(std::floor(position)), 0, intervals - 1);
      const int k1 = std::min(k0 + 1, intervals - 1);
      const double t = std::clamp(position - k0, 0.0, 1.0);
      level.at<uchar>(0, x) = cv::saturate_cast<uchar>(std::floor((1.0 - t) * level_of(k0) + t * level_of(k1)));
    }
    cv::Mat levels, out;
    cv::repeat(level, rows, 1, levels);
    cv::compare(gray, levels, out, cv::CMP_GT);
    return out;
  };
  // close the strokes of the printed text, so a narrow label whose text reaches its edges
  // stays one region
  const auto close_text = [&](cv::Mat& mask) {
    if (parameters.close_text <= 0) return;
    const int size = 2 * parameters.close_text + 1;
    cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_RECT, {size, size}));
  };
  cv::Mat open_binary = binarise(parameters.threshold_factor);
  cv::Mat binary = open_binary.clone();
  close_text(binary);

  // labels are seeded along the lightest rows: each new white pixel there starts a region
  cv::Mat claimed(rows + 2, cols + 2, CV_8U, cv::Scalar(0));
  const double max_area = parameters.max_area_fraction * rows * cols;
  std::vector<LabelQuad> labels;
  // each region is marked in `claimed` with its own value (1-255, reused after 255), so its
  // pixels are found without copying the mask
  int next_mark = 0;
  const auto mark = [&] { return next_mark = next_mark % 254 + 1; };  // 255 marks found labels
  const auto region_of = [&](const cv::Rect& box, int value) {
    return claimed(cv::Rect(box.x + 1, box.y + 1, box.width, box.height)) == value;
  };
  // a region cut by the image border is no whole label (it enters or leaves the view)
  const auto whole = [&](const cv::Rect& box) {
    return box.x > 0 && box.y > 0 && box.x + box.width < cols && box.y + box.height < rows;
  };
  // the label a region (a mask whose top-left pixel is at `origin`) outlines, if it is one
  const auto shape_of = [&](const cv::Mat& region, cv::Point origin, int interval) -> std::optional<LabelQuad> {
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(region, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE, origin);
    if (contours.empty()) return std::nullopt;
    const auto& boundary = *std::max_element(contours.begin(), contours.end(), [](const auto& a, const auto& b) {
      return cv::contourArea(a) < cv::contourArea(b);
    });
    const double area = cv::contourArea(boundary);
    if (area < parameters.min_area || area > max_area) return std::nullopt;
    // curvature analysis: the boundary reduced to its corners must be a parallelogram
    std::vector<cv::Point> polygon;
    cv::approxPolyDP(boundary, polygon, parameters.approximation * cv::arcLength(boundary, true), true);
    if (!is_parallelogram(polygon, parameters.parallel_tolerance)) return std::nullopt;
    std::array<cv::Point2f, 4> corners;
    for (std::size_t i = 0; i < 4; ++i) corners[i] = polygon[i];
    LabelQuad label{order_corners(corners), area, interval};
    const double width = cv::norm(label.corners[1] - label.corners[0]), height = cv::norm(label.corners[3] - label.corners[0]);
    if (height <= 0.0 || width / height < parameters.min_aspect) return std::nullopt;
    return label;
  };
  // two labels side by side on neighbouring spines, joined by the closing across the dark
  // line between them: a column of the region that is dark from top to bottom before the
  // closing, away from its sides, splits it
  const auto gap_column = [&](const cv::Mat& region, const cv::Mat& open) -> int {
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
  };
  // two touching labels with no dark line between them (pressed books, labels as wide as
  // their spines) join in one region wider than a label may be; their papers still differ in
  // grey (age, print, light), and the column where one flat level steps to the other splits
  // them. A narrower region is one label, whatever steps its paper shows (a shadow's edge)
  const auto step_column = [&](const cv::Mat& region, cv::Point origin) -> int {
    if (parameters.step_fraction <= 0.0) return -1;
    // the region's own extent (a part of a split keeps its parent's size): its rows' mean
    // span, which a tilt does not widen, against its height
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
    if (filled_rows < 8 || last - first < 16 || span < parameters.max_label_aspect * filled_rows * filled_rows) return -1;
    // each column's paper: the upper quartile of its grey within the region (the text is dark)
    const cv::Mat grey = gray(cv::Rect(origin, region.size()));
    std::vector<int> paper(static_cast<std::size_t>(region.cols), -1);
    std::vector<uchar> values;
    for (int x = first; x <= last; ++x) {
      values.clear();
      for (int y = 0; y < region.rows; ++y) {
        if (region.at<uchar>(y, x) != 0) values.push_back(grey.at<uchar>(y, x));
      }
      if (static_cast<int>(values.size()) < std::max(filled_rows / 2, 1)) continue;
      const auto quartile = values.begin() + static_cast<std::ptrdiff_t>(3 * values.size() / 4);
      std::nth_element(values.begin(), quartile, values.end());
      paper[static_cast<std::size_t>(x)] = *quartile;
    }
    // a step between flat levels, 4 columns each side, away from the region's sides; between
    // them up to 4 columns where one paper meets the other (too sparse to tell, or of a grey
    // between, where the seam is soft), and the split is in their middle
    constexpr int kSide = 4, kSeam = 4;
    const auto level = [&](int from, int to, double& mean) {
      int low = 255, high = 0, sum = 0;
      for (int x = from; x < to; ++x) {
        const int v = paper[static_cast<std::size_t>(x)];
        if (v < 0) return false;
        low = std::min(low, v);
        high = std::max(high, v);
        sum += v;
      }
      mean = static_cast<double>(sum) / (to - from);
      return high - low <= std::max(2.0, parameters.flat_fraction * mean);
    };
    int best = -1;
    double largest = 0.0;
    const int margin = std::max((last - first + 1) / 5, kSide);
    for (int x = first + margin; x <= last + 1 - margin; ++x) {
      // x: the first column right of the left level
      double left = 0.0;
      if (!level(x - kSide, x, left)) continue;
      for (int right_from = x; right_from <= x + kSeam && right_from + kSide <= last + 1; ++right_from) {
        double right = 0.0;
        if (!level(right_from, right_from + kSide, right)) continue;
        const double step = std::abs(left - right);
        if (step >= parameters.step_fraction * std::max(left, right) && step > largest) {
          largest = step;
          best = (x + right_from) / 2;
        }
        break;
      }
    }
    return best;
  };
  // a region as one label, or as the labels it joins (split at a dark column, else at a step
  // in its paper's grey; each part may be split once more)
  // (`open`: the region's pixels before the closing, of the region's size; `cut`: a side
  // border cuts the region, so one part of a split at a dark column may be a label the border
  // cuts, whatever its shape, and the other is kept alone)
  const auto labels_of = [&](const cv::Mat& region, const cv::Mat& open, cv::Point origin, int interval, bool cut) {
    const auto split = [&](const auto& self, const cv::Mat& part, int depth) -> std::vector<LabelQuad> {
      // (`stepped`: split where the paper's grey steps; there a part may be a sliver of the
      // neighbour's label, too small to pass for one, and the other is kept alone)
      const auto halves = [&](int column, bool stepped) {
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
          a = self(self, left, depth - 1);
          b = self(self, right, depth - 1);
        } else {
          if (auto label = shape_of(left, origin, interval)) a.push_back(*label);
          if (auto label = shape_of(right, origin, interval)) b.push_back(*label);
        }
        if (stepped || cut ? a.empty() && b.empty() : a.empty() || b.empty()) return std::vector<LabelQuad>{};
        a.insert(a.end(), b.begin(), b.end());
        return a;
      };
      if (const int gap = gap_column(part, open); gap > 0) {
        if (std::vector<LabelQuad> found = halves(gap, false); !found.empty()) return found;
      }
      if (const int step = step_column(part, origin); step > 0) {
        if (std::vector<LabelQuad> found = halves(step, true); !found.empty()) return found;
      }
      std::vector<LabelQuad> found;
      if (auto label = shape_of(part, origin, interval)) found.push_back(*label);
      return found;
    };
    return split(split, region, 1);
  };
  // the region of `mask` grown from `seed`, as a label if it is one; marks it in `claimed`
  const auto trace = [&](const cv::Mat& mask, cv::Point seed, int interval, cv::Rect& box, int value) {
    cv::floodFill(mask, claimed, seed, 255, &box, 0, 0, 4 | cv::FLOODFILL_MASK_ONLY | (value << 8));
    // a region the border cuts is no whole label, but one that only the left or right border
    // cuts may join one to the label the border cuts (labels side by side, joined across the
    // line between them, as a sweep brings them in): of its parts, those clear of the border
    // are labels. Regions the top or bottom border cuts (shelf boards, spines) are not split:
    // they are most of the cut ones, and a label beside one would be cut too.
    const bool cut = !whole(box);
    const bool clear_of_top_and_bottom = box.y > 0 && box.y + box.height < rows;
    if ((cut && !clear_of_top_and_bottom) || box.area() < parameters.min_area) return std::vector<LabelQuad>{};
    std::vector<LabelQuad> found = labels_of(region_of(box, value), open_binary(box), box.tl(), interval, cut);
    if (cut) {
      std::erase_if(found, [&](const LabelQuad& label) {
        return !whole(cv::boundingRect(std::vector<cv::Point2f>(label.corners.begin(), label.corners.end())));
      });
    }
    return found;
  };
  // (`label_row` < 0: each interval's lightest row, where it seeds; else that row everywhere)
  // (`refine`: a region that is no label is binarised again, see below; `columns`, when not
  // empty: only the columns where it is nonzero seed)
  const auto seed_labels = [&](const cv::Mat& mask, int label_row, bool refine, const std::vector<uchar>& columns) {
  for (int k = 0; k < intervals; ++k) {
    if (label_row < 0 && !seeds[static_cast<std::size_t>(k)]) continue;
    const int row = label_row >= 0 ? label_row : lightest_row[static_cast<std::size_t>(k)];
    for (int col = begin[static_cast<std::size_t>(k)]; col < begin[static_cast<std::size_t>(k) + 1]; ++col) {
      if (!columns.empty() && columns[static_cast<std::size_t>(col)] == 0) continue;
      if (mask.at<uchar>(row, col) == 0 || claimed.at<uchar>(row + 1, col + 1) != 0) continue;
      cv::Rect box;
      const int value = mark();
      if (const std::vector<LabelQuad> found = trace(mask, {col, row}, k, box, value); !found.empty()) {
        labels.insert(labels.end(), found.begin(), found.end());
        continue;
      }
      // the region was no label: a label on a light spine merges with it. Binarise the
      // region again, at a share of its own brightest pixel, and trace what stands out
      // (a region whose box is smaller than a label holds none, nor do its parts)
      if (!refine || parameters.refine_factor <= 0.0 || box.area() < parameters.min_area) continue;
      const cv::Mat region = region_of(box, value);
      double paper = 0.0;
      cv::minMaxLoc(gray(box), nullptr, &paper, nullptr, nullptr, region);
      cv::Mat strict = (gray(box) >= parameters.refine_factor * paper) & region;
      if (!grey_paper.empty()) strict &= grey_paper(box);
      // what stands out lies, once closed, within its bounding box grown by the closing's
      // reach: a box too small for a label (most often none at all, a coloured spine or a
      // shelf board, or the one brightest pixel) holds none, and the closing and the outline
      // below would only cost time
      const int closing_reach = std::max(3 * parameters.close_text, 0);
      const cv::Rect bright = cv::boundingRect(strict);
      const cv::Rect grown(bright.x - closing_reach, bright.y - closing_reach, bright.width + 2 * closing_reach,
                           bright.height + 2 * closing_reach);
      if (bright.empty() || (grown & cv::Rect(0, 0, box.width, box.height)).area() < parameters.min_area) continue;
      const cv::Mat strict_open = strict.clone();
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
      // the parts are traced in a mask of their own; the loose region stays claimed
      cv::Mat part_claimed(box.height + 2, box.width + 2, CV_8U, cv::Scalar(0));
      for (int y = 0; y < strict.rows; ++y) {
        for (int x = 0; x < strict.cols; ++x) {
          if (strict.at<uchar>(y, x) == 0 || part_claimed.at<uchar>(y + 1, x + 1) != 0) continue;
          cv::Rect part;
          cv::floodFill(strict, part_claimed, {x, y}, 255, &part, 0, 0, 4 | cv::FLOODFILL_MASK_ONLY | (255 << 8));
          const cv::Rect global = part + box.tl();
          // this part's pixels, then marked as done (255 would match the next part too)
          cv::Mat part_mask = part_claimed(cv::Rect(part.x + 1, part.y + 1, part.width, part.height));
          const cv::Mat piece = part_mask == 255;
          part_mask.setTo(254, piece);
          if (!whole(global)) continue;
          const std::vector<LabelQuad> found = labels_of(piece, strict_open(part), global.tl(), k, false);
          labels.insert(labels.end(), found.begin(), found.end());
        }
      }
    }
  }
  };
  seed_labels(binary, -1, true, {});

  // labels on aged, greyer paper fall under the threshold that white labels set: a second,
  // lower threshold finds them among what is not claimed yet, and keeps only regions of a
  // label's height at the labels' height in the image (all labels are about as tall and
  // stand at about the same height)
  if ((parameters.dark_label_factor > 0.0 || parameters.local_contrast > 1.0) && !labels.empty()) {
    std::vector<float> heights, tops;
    for (const LabelQuad& label : labels) {
      heights.push_back(0.5F * (label.corners[3].y - label.corners[0].y + label.corners[2].y - label.corners[1].y));
      tops.push_back(0.5F * (label.corners[0].y + label.corners[1].y));
    }
    std::nth_element(heights.begin(), heights.begin() + static_cast<std::ptrdiff_t>(heights.size() / 2), heights.end());
    std::nth_element(tops.begin(), tops.begin() + static_cast<std::ptrdiff_t>(tops.size() / 2), tops.end());
    const float height = heights[heights.size() / 2], top = tops[tops.size() / 2];
    const auto like_the_others = [&](const LabelQuad& label) {
      const float h = 0.5F * (label.corners[3].y - label.corners[0].y + label.corners[2].y - label.corners[1].y);
      const float t = 0.5F * (label.corners[0].y + label.corners[1].y);
      return h > 0.75F * height && h < 1.35F * height && std::abs(t - top) < 0.35F * height;
    };
    // what the earlier passes claimed and rejected may hold dim labels (a region that ran
    // from a shelf board into them): only the labels found stay claimed
    // (`cleared`: the rows of the image where marks are cleared; the passes trace nowhere else)
    const auto claim_labels = [&](cv::Range cleared) {
      claimed.rowRange(cleared.start, cleared.end + 2).setTo(0);
      for (const LabelQuad& label : labels) {
        std::vector<cv::Point> polygon;
        for (const cv::Point2f& c : label.corners) polygon.emplace_back(static_cast<int>(std::lround(c.x)) + 1, static_cast<int>(std::lround(c.y)) + 1);
        cv::fillConvexPoly(claimed, polygon, cv::Scalar(255));
        cv::polylines(claimed, polygon, true, cv::Scalar(255), 3);
      }
    };
    // seeded along the row through the middle of the labels found, which crosses the dim
    // ones too where an interval's lightest row runs along a shelf board instead
    const int label_row = std::clamp(static_cast<int>(top + height / 2), 0, rows - 1);
    const auto keep_like_the_others = [&](std::size_t from) {
      labels.erase(std::remove_if(labels.begin() + static_cast<std::ptrdiff_t>(from), labels.end(),
                                  [&](const LabelQuad& label) { return !like_the_others(label); }),
                   labels.end());
    };
    // the labels' row: as far as a label like the others may reach
    const int y0 = std::clamp(static_cast<int>(top - 0.4F * height), 0, rows - 1);
    const int y1 = std::clamp(static_cast<int>(top + 1.4F * height), y0 + 1, rows);
    const cv::Rect band(0, y0, cols, y1 - y0);
    // the closed mask of the pass that runs, one buffer for both (fresh pages cost more than
    // clearing them)
    cv::Mat closed;
    if (parameters.dark_label_factor > 0.0) {
      const std::size_t first_pass = labels.size();
      claim_labels(cv::Range(0, rows));
      open_binary = binarise(parameters.threshold_factor * parameters.dark_label_factor);
      open_binary.copyTo(closed);
      close_text(closed);
      seed_labels(closed, label_row, true, {});
      keep_like_the_others(first_pass);
    }

    // a label no brighter than the labels' threshold anywhere (aged paper in dim light, on a
    // dark spine) is still brighter than its own spine, which shows above and below it: a
    // third pass, over the labels' row only, compares each pixel with the darker of the
    // spine's mean brightness in its column a little above and a little below the labels.
    // It looks only where the earlier passes found no label, so it adds labels and never
    // changes those they found
    if (parameters.local_contrast > 1.0) {
      // the columns no label found covers, in runs at least as wide as a label may be
      std::vector<uchar> free(static_cast<std::size_t>(cols), 1);
      for (const LabelQuad& label : labels) {
        const int x0 = std::clamp(static_cast<int>(std::floor(std::min(label.corners[0].x, label.corners[3].x))) - 1, 0, cols);
        const int x1 = std::clamp(static_cast<int>(std::ceil(std::max(label.corners[1].x, label.corners[2].x))) + 2, 0, cols);
        std::fill(free.begin() + x0, free.begin() + x1, uchar{0});
      }
      const int narrowest = std::max(2, static_cast<int>(parameters.min_aspect * height));
      // the windows searched: each free run and the margin beside it, up to the labels found
      // (whose outlines stay claimed), merged where they touch
      std::vector<std::pair<int, int>> windows;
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
      // the strips above and below the labels, where their spines show. Both must be in view
      // (half of each at least): with one, the image's border or the shelf board would be
      // the only reference, and the darker of the two guards against a bright one
      const float above_from = top - 0.45F * height, above_to = top - 0.1F * height;
      const float below_from = top + 1.1F * height, below_to = top + 1.45F * height;
      const bool both_strips = above_from + above_to >= 0.0F && below_from + below_to <= 2.0F * static_cast<float>(rows);
      const std::size_t second_pass = labels.size();
      if (!windows.empty() && both_strips) {
        // per column of the windows: the spine's level (the darker strip's mean brightness
        // times local_contrast) and whether it is coloured (mostly not grey, in both strips)
        const auto rows_of = [&](float from, float to) {
          return std::pair<int, int>(std::clamp(static_cast<int>(from), 0, rows), std::clamp(static_cast<int>(to), 0, rows));
        };
        const std::array<std::pair<int, int>, 2> strips = {rows_of(above_from, above_to), rows_of(below_from, below_to)};
        std::vector<uchar> level(static_cast<std::size_t>(cols), 255), coloured(static_cast<std::size_t>(cols), 0);
        std::vector<uchar> searched(static_cast<std::size_t>(cols), 0);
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
            level[c] = cv::saturate_cast<uchar>(static_cast<float>(parameters.local_contrast) * spine[c] + 1.0F);
            coloured[c] = !grey_paper.empty() && grey_share[c] < 0.5F ? 255 : 0;
          }
        }
        // paper: brighter than its spine, or on a coloured spine any grey pixel not in shadow
        // (grey paper stands out there by its colour alone, as bright as the spine as it may
        // be); grey in colour images
        const int lit = static_cast<int>(std::floor(parameters.paper_floor * lightest));
        const auto paper = [&](const uchar* g, const uchar* paper_row, int x) {
          const auto c = static_cast<std::size_t>(x);
          const bool stands_out = g[x] > level[c] || (coloured[c] != 0 && g[x] > lit);
          return stands_out && (paper_row == nullptr || paper_row[x] != 0);
        };
        const auto paper_row_of = [&](int y) { return grey_paper.empty() ? nullptr : grey_paper.ptr<uchar>(y); };
        // it seeds along the labels' row only: with no paper there (the closing reaches a
        // pixel either side), nothing can start a region and the pass is done
        bool seeded = false;
        const int reach = std::max(parameters.close_text, 0);
        for (int y = std::max(band.y, label_row - reach); !seeded && y <= std::min(band.y + band.height - 1, label_row + reach); ++y) {
          const uchar* g = gray.ptr<uchar>(y);
          const uchar* paper_row = paper_row_of(y);
          for (int x = 0; x < cols && !seeded; ++x) {
            bool near_free = false;
            for (int d = -reach; d <= reach && !near_free; ++d) {
              near_free = x + d >= 0 && x + d < cols && free[static_cast<std::size_t>(x + d)] != 0;
            }
            seeded = near_free && searched[static_cast<std::size_t>(x)] != 0 && paper(g, paper_row, x);
          }
        }
        if (seeded) {
          // the masks over the labels' row (the level of a column not searched is 255, which
          // no pixel exceeds), and cleared in the rows beside it that the closing reads and the
          // tracing could step into; they are read nowhere else
          cv::Mat levels, brighter;
          cv::repeat(cv::Mat(1, cols, CV_8U, level.data()), band.height, 1, levels);
          cv::compare(gray(band), levels, brighter, cv::CMP_GT);
          if (!grey_paper.empty()) {
            cv::Mat coloured_band, lit_band;
            cv::repeat(cv::Mat(1, cols, CV_8U, coloured.data()), band.height, 1, coloured_band);
            cv::compare(gray(band), lit, lit_band, cv::CMP_GT);
            brighter |= coloured_band & lit_band;
            brighter &= grey_paper(band);
          }
          const int c0 = std::max(0, band.y - reach - 1), c1 = std::min(rows, band.y + band.height + reach + 1);
          closed.create(rows, cols, CV_8U);
          for (cv::Mat* mask : {&open_binary, &closed}) {
            mask->rowRange(c0, band.y).setTo(0);
            mask->rowRange(band.y + band.height, c1).setTo(0);
            brighter.copyTo((*mask)(band));
          }
          // the text closed within the windows' span of the row
          cv::Mat span = closed(cv::Rect(windows.front().first, band.y, windows.back().second - windows.front().first, band.height));
          close_text(span);
          claim_labels(cv::Range(c0, c1));
          // its masks keep grey paper brighter than its spine already: a region that is no
          // label here is none, and binarising it again would only cost time
          seed_labels(closed, label_row, false, free);
          keep_like_the_others(second_pass);
        }
      }
    }
  }
  std::sort(labels.begin(), labels.end(),
            [](const LabelQuad& a, const LabelQuad& b) { return a.corners[0].x < b.corners[0].x; });
  return labels;
}

}  // namespace librarian::vision
