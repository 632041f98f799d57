#include "librarian/vision/glyph_shape.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <optional>
#include <string_view>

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

// widest row of the top fifth of the filled outline over the widest of the bottom fifth
double top_to_bottom_of(const cv::Mat& filled) {
  const int fifth = std::max(1, filled.rows / 5);
  int top = 0, bottom = 0;
  for (int y = 0; y < fifth; ++y) top = std::max(top, cv::countNonZero(filled.row(y)));
  for (int y = filled.rows - fifth; y < filled.rows; ++y) bottom = std::max(bottom, cv::countNonZero(filled.row(y)));
  return bottom > 0 ? static_cast<double>(top) / bottom : 0.0;
}

// share of the rows of the middle 80% of the filled outline whose first ink lies within a
// tenth of its width (a pixel at least) of its left edge: a stem's rows all do, a bowl's few
double left_straightness_of(const cv::Mat& filled) {
  const int first = static_cast<int>(0.1 * filled.rows), last = static_cast<int>(std::ceil(0.9 * filled.rows));
  const int reach = std::max(1, static_cast<int>(std::lround(0.1 * filled.cols)));
  int rows = 0, straight = 0;
  for (int y = first; y < last; ++y) {
    const unsigned char* row = filled.ptr<unsigned char>(y);
    int x = 0;
    while (x < filled.cols && row[x] == 0) ++x;
    if (x == filled.cols) continue;
    ++rows;
    if (x < reach) ++straight;
  }
  return rows > 0 ? static_cast<double>(straight) / rows : 0.0;
}

// the emptier of the filled outline's top-left and bottom-left corners, each a fifth of its
// width and height: a stem meets its bars square (D, B, E), a bowl leaves them empty (O, C)
double left_corners_of(const cv::Mat& filled) {
  const int w = std::max(1, static_cast<int>(std::lround(0.2 * filled.cols)));
  const int h = std::max(1, static_cast<int>(std::lround(0.2 * filled.rows)));
  const double area = static_cast<double>(w) * h;
  const double top = cv::countNonZero(filled(cv::Rect(0, 0, w, h))) / area;
  const double bottom = cv::countNonZero(filled(cv::Rect(0, filled.rows - h, w, h))) / area;
  return std::min(top, bottom);
}

// the glyph of a character's box: the one it overlaps by half (intersection over union)
const GlyphShape* glyph_in(const cv::Rect& box, const std::vector<GlyphShape>& glyphs) {
  for (const GlyphShape& glyph : glyphs) {
    const double overlap = (box & glyph.box).area();
    const double joint = box.area() + glyph.box.area() - overlap;
    if (joint > 0.0 && overlap / joint >= 0.5) return &glyph;
  }
  return nullptr;
}

// of the glyphs mostly inside `box`, the right one when they are two and the left is a dot
// at its foot: a cutter's period and its letter, which the engine read as one character
const GlyphShape* letter_after_dot(const cv::Rect& box, const std::vector<GlyphShape>& glyphs) {
  std::vector<const GlyphShape*> inside;
  for (const GlyphShape& glyph : glyphs) {
    if ((box & glyph.box).area() >= 0.8 * glyph.box.area()) inside.push_back(&glyph);
  }
  if (inside.size() != 2) return nullptr;
  const cv::Rect dot = inside[0]->box, letter = inside[1]->box;
  const bool dot_sized = dot.height <= 0.4 * letter.height && dot.width <= 0.4 * letter.height;
  const bool at_foot = std::abs((dot.y + dot.height) - (letter.y + letter.height)) <= 0.2 * letter.height;
  return dot_sized && at_foot && dot.x + dot.width <= letter.x ? inside[1] : nullptr;
}

// a bar: no hole, narrow, as wide at its top as at its foot (an I; an A is a wide triangle)
bool bar_shaped(const GlyphShape& glyph, const ShapeLimits& limits) {
  return glyph.holes == 0 && glyph.box.height > 0 && glyph.box.width <= limits.max_i_width * glyph.box.height &&
         glyph.top_to_bottom <= limits.max_i_taper && glyph.top_to_bottom * limits.max_i_taper >= 1.0;
}

// what the glyph's shape says a character read as `c` in a digit's place is, where it says
// so clearly
char digit_by_shape(char c, const GlyphShape& glyph, const ShapeLimits& limits) {
  // a ring: 0, or O before the line is normalised
  const bool ring = c == '0' || c == 'O';
  if (!ring && (c == '6' || c == '8' || c == '9')) return zero_shaped(glyph, limits) ? '0' : c;
  if (ring && glyph.holes == 1 && glyph.hole_offset <= -limits.min_nine_six_offset) return '9';
  if (ring && glyph.holes == 1 && glyph.hole_offset >= limits.min_nine_six_offset) return '6';
  return c;
}

// the same for a stem read in a cutter letter's place: a T's bar has no foot under it, an
// I is as wide below as above. A 1 there is a letter misread, unless the place may hold a
// stacked class decimal (".15"), where some fonts' 1, a flag and no foot, is as wide on top
// as a small T.
// `decimal_may_stand`: a 1 there may be a class decimal's digit of some fonts' (a flag and no
// foot); `line_opening`: any stem there may be a year's 1 (a line whose period was not read)
char letter_by_shape(char c, const GlyphShape& glyph, bool decimal_may_stand, bool line_opening,
                     const ShapeLimits& limits) {
  if (c == 'A') return bar_shaped(glyph, limits) ? 'I' : c;
  const bool stem = c == 'I' || c == 'l' || c == '1';
  const bool unsure = line_opening || (decimal_may_stand && c == '1');
  const double min_top_to_bottom = unsure ? limits.min_t_top_to_bottom_unsure : limits.min_t_top_to_bottom;
  return stem && glyph.holes == 0 && glyph.top_to_bottom >= min_top_to_bottom ? 'T' : c;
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
    glyph.top_to_bottom = top_to_bottom_of(filled);
    glyph.left_straightness = left_straightness_of(filled);
    glyph.left_corners = left_corners_of(filled);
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

bool stem_shaped(const GlyphShape& glyph, const ShapeLimits& limits) {
  return glyph.left_straightness >= limits.min_d_left_straightness && glyph.left_corners >= limits.min_d_left_corners;
}

bool zero_shaped(const GlyphShape& glyph, const ShapeLimits& limits) {
  return glyph.holes > 0 && glyph.solidity >= limits.min_solidity && glyph.waist >= limits.min_waist &&
         glyph.hole_span >= limits.min_hole_span && std::abs(glyph.hole_offset) <= limits.max_hole_offset;
}

std::string undo_shape_misreads(const cv::Mat& line, const LineReading& reading, int line_index, int line_count,
                                const ShapeLimits& limits) {
  const std::string& text = reading.text;
  if (reading.character_boxes.size() != text.size()) return text;
  std::optional<std::vector<GlyphShape>> glyphs;  // traced when a character needs them
  std::string out = text;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == ' ' || text[i] == '.') continue;
    const bool word_start = i == 0 || text[i - 1] == ' ' || text[i - 1] == '.';
    // a cutter's letter stands after a period, unless the period follows a part's word
    // ("v.1"); the class letters' first opens the first line
    const bool after_period =
        i > 0 && text[i - 1] == '.' && !(i > 1 && std::islower(static_cast<unsigned char>(text[i - 2])));
    // the first line below the class number opens with the first cutter, its period perhaps
    // lost; or with a stacked class decimal, or (no cutter) a year
    const bool line_opening = line_index == 2 && i == 0;
    const bool cutter_letter = (line_index == 0 && i == 0) || (line_index >= 2 && after_period) || line_opening;
    // the digits: the class number's line, and the rest of the words below it (a word's
    // first character there may be a cutter's letter, G read as 6)
    const bool digit = line_index == 1 || (line_index >= 2 && !word_start);
    // a word's opening below the class number, but a part's number ("v.1"): there an O or 0
    // opens a cutter (a year opens with 1 or 2), or, after the period of a stacked class
    // decimal, is its digit (".05"); a D when its left side is a stem with square corners,
    // which no zero of the fonts seen has
    const bool part_number = i > 1 && text[i - 1] == '.' && std::islower(static_cast<unsigned char>(text[i - 2]));
    if (line_index >= 2 && word_start && !part_number && (text[i] == 'O' || text[i] == '0')) {
      if (!glyphs) glyphs = glyph_shapes(line);
      const GlyphShape* glyph = glyph_in(reading.character_boxes[i], *glyphs);
      if (glyph && stem_shaped(*glyph, limits)) out[i] = 'D';
      continue;
    }
    if (!cutter_letter && !digit) continue;
    // only these can be read otherwise
    const std::string_view changeable = cutter_letter ? "AIl1" : "0O689";
    if (changeable.find(text[i]) == std::string_view::npos) continue;
    if (!glyphs) glyphs = glyph_shapes(line);
    const GlyphShape* glyph = glyph_in(reading.character_boxes[i], *glyphs);
    // an A read over a cutter's period and a bar: the period and an I (the line's
    // normalisation gives the period back)
    if (!glyph && cutter_letter && text[i] == 'A') {
      const GlyphShape* letter = letter_after_dot(reading.character_boxes[i], *glyphs);
      if (letter && bar_shaped(*letter, limits)) out[i] = 'I';
      continue;
    }
    if (!glyph) continue;
    // on a stacked label the third line may be the class number's decimal
    const bool decimal_may_stand = line_index == 2 && line_count >= 4;
    out[i] = cutter_letter ? letter_by_shape(text[i], *glyph, decimal_may_stand, line_opening, limits)
                           : digit_by_shape(text[i], *glyph, limits);
  }
  return out;
}

}  // namespace librarian::vision
