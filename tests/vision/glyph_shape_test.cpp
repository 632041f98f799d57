#include "librarian/vision/glyph_shape.h"

#include <gtest/gtest.h>

#include <string>

#include <opencv2/imgproc.hpp>

#include "librarian/common/error.h"

namespace librarian::vision {
namespace {

constexpr int kHeight = 60;

cv::Mat blank_line(int width) { return cv::Mat(kHeight, width, CV_8U, cv::Scalar(255)); }

// a label font's zero: an oval ring with a bar across its middle, which splits the
// counter in two as the blurred dot of a dotted zero does
void draw_barred_zero(cv::Mat& line, int centre_x) {
  const cv::Point centre(centre_x, kHeight / 2);
  cv::ellipse(line, centre, cv::Size(10, 17), 0, 0, 360, cv::Scalar(0), 4);
  cv::line(line, centre - cv::Point(9, 0), centre + cv::Point(9, 0), cv::Scalar(0), 3);
}

// a character in a plain sans-serif font, its box about 20 px wide
void draw_character(cv::Mat& line, char c, int left_x) {
  cv::putText(line, std::string(1, c), cv::Point(left_x, kHeight - 14), cv::FONT_HERSHEY_SIMPLEX, 1.3, cv::Scalar(0), 3,
              cv::LINE_8);
}

// `chars` printed 28 px apart
cv::Mat printed_line(const std::string& chars) {
  cv::Mat line = blank_line(static_cast<int>(28 * chars.size()) + 8);
  for (std::size_t i = 0; i < chars.size(); ++i) draw_character(line, chars[i], 4 + 28 * static_cast<int>(i));
  return line;
}

GlyphShape only_glyph(const cv::Mat& line) {
  const std::vector<GlyphShape> glyphs = glyph_shapes(line);
  EXPECT_EQ(glyphs.size(), 1u);
  return glyphs.empty() ? GlyphShape{} : glyphs.front();
}

TEST(GlyphShapeTest, BarredZeroIsAnOvalWithTwoCentredHoles) {
  cv::Mat line = blank_line(60);
  draw_barred_zero(line, 30);
  const GlyphShape zero = only_glyph(line);
  EXPECT_EQ(zero.holes, 2);
  EXPECT_GT(zero.solidity, 0.97);
  EXPECT_GT(zero.waist, 0.9);
  EXPECT_NEAR(zero.hole_offset, 0.0, 0.05);
  EXPECT_TRUE(zero_shaped(zero));
}

TEST(GlyphShapeTest, PlainZeroIsZeroShapedAndSixEightNineAreNot) {
  for (const char c : std::string("0689")) {
    cv::Mat line = blank_line(60);
    draw_character(line, c, 18);
    const GlyphShape glyph = only_glyph(line);
    EXPECT_GE(glyph.holes, 1) << c;
    EXPECT_EQ(zero_shaped(glyph), c == '0') << c << ": solidity " << glyph.solidity << ", waist " << glyph.waist
                                            << ", hole span " << glyph.hole_span << ", offset " << glyph.hole_offset;
  }
}

TEST(GlyphShapeTest, GlyphsComeLeftToRightWithoutSpecks) {
  cv::Mat line = blank_line(120);
  draw_character(line, '8', 60);
  draw_character(line, '1', 10);
  line.at<std::uint8_t>(3, 100) = 0;  // a speck of noise
  const std::vector<GlyphShape> glyphs = glyph_shapes(line);
  ASSERT_EQ(glyphs.size(), 2u);
  EXPECT_LT(glyphs[0].box.x, glyphs[1].box.x);
  EXPECT_EQ(glyphs[0].holes, 0);  // the 1
  EXPECT_EQ(glyphs[1].holes, 2);  // the 8
}

// "6500" printed with barred zeros, which an engine reads as "6588"
cv::Mat class_number_line() {
  cv::Mat line = blank_line(120);
  draw_character(line, '6', 4);
  draw_character(line, '5', 32);
  draw_barred_zero(line, 72);
  draw_barred_zero(line, 102);
  return line;
}

// what an engine reports: `text` with each character's box, here its glyph's (spaces none)
LineReading engine_reading(const cv::Mat& line, const std::string& text) {
  const std::vector<GlyphShape> glyphs = glyph_shapes(line);
  LineReading reading;
  reading.text = text;
  std::size_t next = 0;
  for (const char c : text) {
    reading.character_boxes.push_back(c == ' ' || next >= glyphs.size() ? cv::Rect() : glyphs[next++].box);
  }
  return reading;
}

TEST(GlyphShapeTest, ZeroShapedGlyphsReadAsSixEightOrNineBecomeZeros) {
  const cv::Mat line = class_number_line();
  EXPECT_EQ(undo_shape_misreads(line, engine_reading(line, "6588"), 1, 4), "6500");
  EXPECT_EQ(undo_shape_misreads(line, engine_reading(line, "6596"), 1, 4), "6500");
  EXPECT_EQ(undo_shape_misreads(line, engine_reading(line, "65 8 8"), 1, 4), "65 0 0");
  // the real 6 stays a 6; a 0 read as 0 is left as read
  EXPECT_EQ(undo_shape_misreads(line, engine_reading(line, "6500"), 1, 4), "6500");
}

TEST(GlyphShapeTest, NinesAndSixesReadAsZerosAreToldByTheirHoles) {
  const cv::Mat line = printed_line("960");
  const std::vector<GlyphShape> glyphs = glyph_shapes(line);
  ASSERT_EQ(glyphs.size(), 3u);
  EXPECT_EQ(glyphs[2].holes, 1);
  EXPECT_LT(glyphs[0].hole_offset, -0.1);
  EXPECT_GT(glyphs[1].hole_offset, 0.1);
  EXPECT_EQ(undo_shape_misreads(line, engine_reading(line, "000"), 1, 4), "960");
  EXPECT_EQ(undo_shape_misreads(line, engine_reading(line, "OO0"), 1, 4), "960");
  // a zero's hole is centred: it stays a zero
  EXPECT_EQ(undo_shape_misreads(line, engine_reading(line, "960"), 1, 4), "960");
}

// a part's number, "v." and `number`, printed
cv::Mat part_number_line(char number) {
  cv::Mat part = blank_line(90);
  draw_character(part, 'v', 0);
  draw_character(part, '.', 22);
  draw_character(part, number, 40);
  return part;
}

// a cutter's line, "." `letter` "2", the letter `letter_x` from the left; without the period,
// the letter at the line's start
cv::Mat cutter_line(char letter, int letter_x, bool period = true) {
  cv::Mat line = blank_line(90);
  if (period) draw_character(line, '.', 0);
  draw_character(line, letter, period ? letter_x : 4);
  draw_character(line, '2', period ? 50 : 40);
  return line;
}

TEST(GlyphShapeTest, ACuttersTReadAsIIsToldByItsBar) {
  // ".T2" and ".I2"
  const cv::Mat t_line = cutter_line('T', 18), i_line = cutter_line('I', 24);
  const std::vector<GlyphShape> t_glyphs = glyph_shapes(t_line), i_glyphs = glyph_shapes(i_line);
  ASSERT_EQ(t_glyphs.size(), 3u);
  ASSERT_EQ(i_glyphs.size(), 3u);
  EXPECT_GT(t_glyphs[1].top_to_bottom, 2.0);
  EXPECT_NEAR(i_glyphs[1].top_to_bottom, 1.0, 0.1);
  EXPECT_EQ(undo_shape_misreads(t_line, engine_reading(t_line, ".I2"), 2, 4), ".T2");
  EXPECT_EQ(undo_shape_misreads(t_line, engine_reading(t_line, ".12"), 2, 3), ".T2");
  EXPECT_EQ(undo_shape_misreads(t_line, engine_reading(t_line, ".12"), 3, 5), ".T2");
  EXPECT_EQ(undo_shape_misreads(i_line, engine_reading(i_line, ".I2"), 2, 4), ".I2");
  // where a digit may stand too, only a glyph far wider at its top is a T: a stacked label's
  // class decimal (".12", the third of four lines), and the third line's opening when its
  // cutter's period was not read ("12"); this font's own 1 (a flag, no foot) stays a 1
  const cv::Mat one_line = cutter_line('1', 24), bare_t = cutter_line('T', 0, false),
                bare_one = cutter_line('1', 0, false);
  const std::vector<GlyphShape> one_glyphs = glyph_shapes(one_line);
  ASSERT_EQ(one_glyphs.size(), 3u);
  EXPECT_GT(one_glyphs[1].top_to_bottom, 1.25);
  EXPECT_LT(one_glyphs[1].top_to_bottom, 2.5);
  EXPECT_GT(t_glyphs[1].top_to_bottom, 2.5);
  EXPECT_EQ(undo_shape_misreads(one_line, engine_reading(one_line, ".12"), 2, 4), ".12");
  // read as I there it is no digit: the usual limit holds
  EXPECT_EQ(undo_shape_misreads(one_line, engine_reading(one_line, ".I2"), 2, 4), ".T2");
  EXPECT_EQ(undo_shape_misreads(t_line, engine_reading(t_line, ".12"), 2, 4), ".T2");
  EXPECT_EQ(undo_shape_misreads(bare_one, engine_reading(bare_one, "12"), 2, 3), "12");
  EXPECT_EQ(undo_shape_misreads(bare_t, engine_reading(bare_t, "12"), 2, 3), "T2");
  EXPECT_EQ(undo_shape_misreads(bare_t, engine_reading(bare_t, "I2"), 2, 4), "T2");
  // below the third line a line's opening may be a year's: left as read
  EXPECT_EQ(undo_shape_misreads(bare_t, engine_reading(bare_t, "12"), 3, 5), "12");
  // a digit's place holds no T: the class number's line, and a part's number ("v.I")
  EXPECT_EQ(undo_shape_misreads(t_line, engine_reading(t_line, ".I2"), 1, 4), ".I2");
  const cv::Mat part = part_number_line('T');
  EXPECT_EQ(undo_shape_misreads(part, engine_reading(part, "v.I"), 3, 4), "v.I");
}

TEST(GlyphShapeTest, ACuttersIReadAsAIsToldByItsBar) {
  // ".I2" read ".A2": a bar, no triangle; a real A, read A, stays
  const cv::Mat i_line = cutter_line('I', 24), a_line = cutter_line('A', 18);
  const std::vector<GlyphShape> i_glyphs = glyph_shapes(i_line), a_glyphs = glyph_shapes(a_line);
  ASSERT_EQ(i_glyphs.size(), 3u);
  ASSERT_EQ(a_glyphs.size(), 3u);
  EXPECT_LT(i_glyphs[1].box.width, 0.45 * i_glyphs[1].box.height);
  EXPECT_GT(a_glyphs[1].box.width, 0.6 * a_glyphs[1].box.height);
  EXPECT_EQ(undo_shape_misreads(i_line, engine_reading(i_line, ".A2"), 2, 4), ".I2");
  EXPECT_EQ(undo_shape_misreads(i_line, engine_reading(i_line, "QA2"), 0, 4), "QA2");  // not a letter's place there
  EXPECT_EQ(undo_shape_misreads(a_line, engine_reading(a_line, ".A2"), 2, 4), ".A2");
  // a T's bar is no I's: wider at its top, read A it stays A
  const cv::Mat t_line = cutter_line('T', 18);
  EXPECT_EQ(undo_shape_misreads(t_line, engine_reading(t_line, ".A2"), 2, 4), ".A2");
  // in a digit's place an A is left as read
  EXPECT_EQ(undo_shape_misreads(i_line, engine_reading(i_line, ".A2"), 1, 4), ".A2");
  // the period and the I read as one A, its box over both
  const std::vector<GlyphShape> dot_and_bar = glyph_shapes(i_line);
  LineReading merged;
  merged.text = "A2";
  merged.character_boxes = {dot_and_bar[0].box | dot_and_bar[1].box, dot_and_bar[2].box};
  EXPECT_EQ(undo_shape_misreads(i_line, merged, 2, 4), "I2");
  // over a dot and a real A it stays an A, and over the I and the 2 (no dot) too
  const std::vector<GlyphShape> dot_and_a = glyph_shapes(a_line);
  merged.character_boxes = {dot_and_a[0].box | dot_and_a[1].box, dot_and_a[2].box};
  EXPECT_EQ(undo_shape_misreads(a_line, merged, 2, 4), "A2");
  merged.character_boxes = {dot_and_bar[1].box | dot_and_bar[2].box, cv::Rect()};
  EXPECT_EQ(undo_shape_misreads(i_line, merged, 2, 4), "A2");
}

TEST(GlyphShapeTest, ACuttersDReadAsOIsToldByItsStem) {
  // ".D2" and ".O2"; and a second cutter "D6" on a line of its own, its period not read
  const cv::Mat d_line = cutter_line('D', 18), o_line = cutter_line('O', 18);
  cv::Mat bare_d = blank_line(90);
  draw_character(bare_d, 'D', 4);
  draw_character(bare_d, '6', 34);
  const std::vector<GlyphShape> d_glyphs = glyph_shapes(d_line), o_glyphs = glyph_shapes(o_line);
  ASSERT_EQ(d_glyphs.size(), 3u);
  ASSERT_EQ(o_glyphs.size(), 3u);
  EXPECT_TRUE(stem_shaped(d_glyphs[1]));
  EXPECT_FALSE(stem_shaped(o_glyphs[1]));
  EXPECT_LT(o_glyphs[1].left_corners, 0.4);
  EXPECT_EQ(undo_shape_misreads(d_line, engine_reading(d_line, ".O2"), 2, 4), ".D2");
  EXPECT_EQ(undo_shape_misreads(d_line, engine_reading(d_line, ".02"), 3, 5), ".D2");
  EXPECT_EQ(undo_shape_misreads(o_line, engine_reading(o_line, ".O2"), 2, 4), ".O2");
  EXPECT_EQ(undo_shape_misreads(bare_d, engine_reading(bare_d, "06"), 4, 6), "D6");
  // no letter's place: the class number's line, and a part's number
  EXPECT_EQ(undo_shape_misreads(bare_d, engine_reading(bare_d, "06"), 1, 4), "06");
  const cv::Mat part = part_number_line('D');
  EXPECT_EQ(undo_shape_misreads(part, engine_reading(part, "v.0"), 3, 4), "v.0");
}

TEST(GlyphShapeTest, AYearsFirstDigitIsNoCuttersLetter) {
  // a font whose 1 has a flag and no foot: as wide at the top as a low-resolution T
  const cv::Mat year = printed_line("1987");
  const std::vector<GlyphShape> glyphs = glyph_shapes(year);
  ASSERT_EQ(glyphs.size(), 4u);
  EXPECT_GT(glyphs[0].top_to_bottom, 1.25);
  EXPECT_EQ(undo_shape_misreads(year, engine_reading(year, "1987"), 3, 4), "1987");
  EXPECT_EQ(undo_shape_misreads(year, engine_reading(year, "I987"), 3, 4), "I987");
}

TEST(GlyphShapeTest, BoxesLargerThanTheGlyphStillFindIt) {
  // an engine's box a pixel or two around the glyph, as Tesseract's are
  const cv::Mat line = class_number_line();
  LineReading reading = engine_reading(line, "6588");
  for (cv::Rect& box : reading.character_boxes) box = cv::Rect(box.x - 2, box.y - 1, box.width + 4, box.height + 3);
  EXPECT_EQ(undo_shape_misreads(line, reading, 1, 4), "6500");
}

TEST(GlyphShapeTest, CharactersWhoseBoxesFallOnNoSingleGlyphAreLeftAlone) {
  const cv::Mat line = class_number_line();
  // no boxes: nothing to match the characters to
  LineReading no_boxes;
  no_boxes.text = "6588";
  EXPECT_EQ(undo_shape_misreads(line, no_boxes, 1, 4), "6588");
  // an engine that skipped the 5 and read the first zero in its box: the text has one
  // glyph fewer, and the 8 at the 5's place is not taken for the zero beside it
  const std::vector<GlyphShape> glyphs = glyph_shapes(line);
  ASSERT_EQ(glyphs.size(), 4u);
  LineReading shifted;
  shifted.text = "688";
  shifted.character_boxes = {glyphs[0].box, glyphs[1].box, glyphs[3].box};
  EXPECT_EQ(undo_shape_misreads(line, shifted, 1, 4), "680");
  // a box over two glyphs (the engine read the two zeros as one character)
  LineReading merged;
  merged.text = "658";
  merged.character_boxes = {glyphs[0].box, glyphs[1].box, glyphs[2].box | glyphs[3].box};
  EXPECT_EQ(undo_shape_misreads(line, merged, 1, 4), "658");
  EXPECT_EQ(undo_shape_misreads(line, LineReading{}, 1, 4), "");
}

TEST(GlyphShapeTest, LetterPlacesAreLeftAlone) {
  const cv::Mat line = class_number_line();
  // the first line holds class letters
  EXPECT_EQ(undo_shape_misreads(line, engine_reading(line, "6588"), 0, 4), "6588");
  // on a cutter's line a word's first character may be its letter (G read as 6)
  cv::Mat cutter = blank_line(90);
  draw_barred_zero(cutter, 20);
  draw_character(cutter, '1', 40);
  draw_barred_zero(cutter, 75);
  EXPECT_EQ(undo_shape_misreads(cutter, engine_reading(cutter, "818"), 2, 4), "810");
  EXPECT_EQ(undo_shape_misreads(cutter, engine_reading(cutter, "818"), 1, 4), "010");
}

TEST(GlyphShapeTest, ColourImagesAreRefused) {
  EXPECT_THROW(glyph_shapes(cv::Mat(10, 10, CV_8UC3, cv::Scalar::all(255))), InputError);
}

}  // namespace
}  // namespace librarian::vision
