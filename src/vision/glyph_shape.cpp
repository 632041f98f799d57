#include "librarian/vision/glyph_shape.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "librarian/common/error.h"

namespace librarian::vision {
namespace {

// widest row of the filled outline, and the narrowest in the middle 30% of its height
double waist_of(const cv::Mat& filled) {
  int widest = 0;
  for (int y = 0; y < filled.rows; ++y) widest = std::max(widest, cv::countNonZero(filled.row(y)));
  int narrowest = std::numeric_limits<int>::max();
  const int first = static_cast<int>(0.35 * filled.rows), last = static_cast<int>(0.65 * filled.rows);
  for (int y = first; y <= last; ++y) narrowest = std::min(narrowest, cv::countNonZero(filled.row(y)));
  return widest > 0 ? static_cast<double>(narrowest) / widest : 0.0;
}

}  // namespace

std::vector<GlyphShape> glyph_shapes(const cv::Mat& line, double min_area) {
  if (line.type() != CV_8UC1) throw InputError("glyph shapes: the line image must be 8-bit grey");
  const cv::Mat ink = 255 - line;
  std::vector<std::vector<cv::Point>> contours;
  std::vector<cv::Vec4i> hierarchy;
  // two levels: outer outlines, and the holes inside each
  cv::findContours(ink, contours, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_NONE);
  std::vector<GlyphShape> glyphs;
  for (std::size_t i = 0; i < contours.size(); ++i) {
    if (hierarchy[i][3] >= 0) continue;
    const double area = cv::contourArea(contours[i]);
    if (area < min_area) continue;
    GlyphShape glyph;
    glyph.box = cv::boundingRect(contours[i]);
    std::vector<cv::Point> hull;
    cv::convexHull(contours[i], hull);
    const double hull_area = cv::contourArea(hull);
    glyph.solidity = hull_area > 0.0 ? area / hull_area : 0.0;
    cv::Mat filled = cv::Mat::zeros(glyph.box.size(), CV_8U);
    cv::drawContours(filled, contours, static_cast<int>(i), cv::Scalar(255), cv::FILLED, cv::LINE_8, cv::noArray(), 0,
                     -glyph.box.tl());
    glyph.waist = waist_of(filled);
    int top = std::numeric_limits<int>::max(), bottom = std::numeric_limits<int>::min();
    for (int hole = hierarchy[i][2]; hole >= 0; hole = hierarchy[static_cast<std::size_t>(hole)][0]) {
      // a hole of a pixel or two is a pinhole in a stroke, not a counter
      if (cv::contourArea(contours[static_cast<std::size_t>(hole)]) <= 2.0) continue;
      ++glyph.holes;
      const cv::Rect box = cv::boundingRect(contours[static_cast<std::size_t>(hole)]);
      top = std::min(top, box.y);
      bottom = std::max(bottom, box.y + box.height);
    }
    if (glyph.holes > 0) {
      const double height = glyph.box.height;
      glyph.hole_span = (bottom - top) / height;
      glyph.hole_offset = (0.5 * (top + bottom) - (glyph.box.y + 0.5 * height)) / height;
    }
    glyphs.push_back(glyph);
  }
  std::sort(glyphs.begin(), glyphs.end(), [](const GlyphShape& a, const GlyphShape& b) { return a.box.x < b.box.x; });
  return glyphs;
}

bool zero_shaped(const GlyphShape& glyph, const ZeroShapeLimits& limits) {
  return glyph.holes > 0 && glyph.solidity >= limits.min_solidity && glyph.waist >= limits.min_waist &&
         glyph.hole_span >= limits.min_hole_span && std::abs(glyph.hole_offset) <= limits.max_hole_offset;
}

std::string undo_digit_misreads(const cv::Mat& line, const LineReading& reading, int line_index,
                                const ZeroShapeLimits& limits) {
  const std::string& text = reading.text;
  if (line_index < 1 || reading.character_boxes.size() != text.size()) return text;
  std::vector<GlyphShape> glyphs;
  std::string out = text;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    // a ring read in a digit's place: 0, or O before the line is normalised
    const bool ring = c == '0' || c == 'O';
    if (!ring && c != '6' && c != '8' && c != '9') continue;
    // a cutter's letter may stand here: the class number's line has none
    const bool word_start = i == 0 || text[i - 1] == ' ' || text[i - 1] == '.';
    if (line_index >= 2 && word_start) continue;
    if (glyphs.empty()) glyphs = glyph_shapes(line);
    const cv::Rect& box = reading.character_boxes[i];
    for (const GlyphShape& glyph : glyphs) {
      const double overlap = (box & glyph.box).area();
      const double joint = box.area() + glyph.box.area() - overlap;
      if (joint <= 0.0 || overlap / joint < 0.5) continue;
      if (!ring && zero_shaped(glyph, limits)) out[i] = '0';
      if (ring && glyph.holes == 1 && glyph.hole_offset <= -limits.min_nine_six_offset) out[i] = '9';
      if (ring && glyph.holes == 1 && glyph.hole_offset >= limits.min_nine_six_offset) out[i] = '6';
    }
  }
  return out;
}

}  // namespace librarian::vision
