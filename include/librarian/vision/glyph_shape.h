#pragma once
/// @file
/// The shapes of the glyphs on a binarised text line, and the checks the reader makes with
/// them: a zero read as 6, 8 or 9, a 9 or 6 read as 0, and a T read as I.
///
/// Label fonts often print a dotted or barred zero. At the few pixels a character has in
/// the camera's view the dot runs into the ring or joins both sides as a bar, and OCR
/// engines, trained on plain zeros, read the ring with two holes as 8 and with a dot against
/// one side as 6. The glyph's own outline still tells: a zero is an oval (no waist, no
/// concave side) whose holes sit centred and span most of its height; an 8 has a waist, and
/// the holes of 6 and 9 sit below or above the middle. Some fonts' 9, with a short tail, is
/// read as 0 the other way round; its hole still sits high. And a cutter's T, its bar a
/// pixel or two high, is read as I; but an I is as wide at its foot as at its head.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "librarian/vision/ocr_engine.h"

namespace librarian::vision {

/// The outline of one dark glyph (a connected component of ink).
struct GlyphShape {
  cv::Rect box;           ///< in the line image
  int holes = 0;          ///< enclosed paper regions larger than a speck
  double solidity = 0.0;  ///< the filled outline's area over its convex hull's
  /// The narrowest filled row in the middle 30% of the glyph's height over its widest row.
  double waist = 0.0;
  double hole_span = 0.0;  ///< the holes' joint height over the glyph's height
  /// The holes' joint centre below the glyph's centre, over the glyph's height (negative:
  /// above).
  double hole_offset = 0.0;
  /// The widest filled row of the glyph's top fifth over the widest of its bottom fifth.
  double top_to_bottom = 0.0;
  /// The share of the rows of the middle 80% of its height whose first ink lies within a
  /// tenth of its width of its left edge: about 1 for a stem (D, B), less for a bowl (O).
  double left_straightness = 0.0;
  /// The filled share of the emptier of its top-left and bottom-left corners (a fifth of its
  /// width and height each): high where a stem meets its bars (D), low for a bowl (O).
  double left_corners = 0.0;
};

/// The limits of the shapes told apart. Each measure is dimensionless, a ratio of the
/// glyph's own sizes (GlyphShape). docs/vision.md ("Why the parameters have their values")
/// gives the measurements they were set from.
struct ShapeLimits {
  /// A zero's outline is at least this solid; in [0, 1].
  double min_solidity = 0.955;
  /// A zero's waist is at least this; in [0, 1] (an 8 is narrower at its middle).
  double min_waist = 0.875;
  /// A zero's holes span at least this share of its height; in [0, 1].
  double min_hole_span = 0.5;
  /// A zero's holes sit at most this far, as a share of its height, from its centre; at least 0.
  double max_hole_offset = 0.1;
  /// A glyph read as 0 with one hole at least this far above its centre, as a share of its
  /// height, is a 9, below it a 6. At least 0.
  double min_nine_six_offset = 0.1;
  /// A glyph read as I (or l, 1) in a cutter letter's place, at least this much wider at its
  /// top than at its foot (GlyphShape::top_to_bottom), is a T; an I's head and foot are as
  /// wide. Above 1.
  double min_t_top_to_bottom = 1.25;
  /// Where a digit may stand as well, a glyph is a T only this much wider at its top, for
  /// some fonts' 1 has a flag and no foot: a glyph read as 1 where a stacked label's class
  /// decimal may stand (`.15`; an I or l there keeps the limit above), and any stem opening
  /// the third line when its period was not read (which may be a year). Above
  /// `min_t_top_to_bottom`.
  double min_t_top_to_bottom_unsure = 2.5;
  /// A glyph read as O (or 0) in a cutter letter's place whose left side is a stem with
  /// square corners is a D: its left straightness at least the first, its left corners at
  /// least the second. Each in [0, 1].
  double min_d_left_straightness = 0.95;
  double min_d_left_corners = 0.6;
  /// A glyph read as A in a cutter letter's place that has no hole, is at most `max_i_width`
  /// of its height wide and as wide at its top as at its foot within `max_i_taper` (either
  /// way) is an I: an A is a wide triangle, a sans-serif I a bar. So is an A whose box holds
  /// two glyphs, a dot at the foot of such a bar (the period and the I read as one). Positive;
  /// the taper at least 1.
  double max_i_width = 0.45;
  double max_i_taper = 1.25;
};

/// The glyphs of a binarised line (ink 0, paper 255, 8-bit), left to right. Components of
/// fewer than `min_area` pixels are noise, not glyphs.
std::vector<GlyphShape> glyph_shapes(const cv::Mat& line, double min_area = 4.0);

/// Whether `glyph` has a D's left side: a straight stem with square corners.
bool stem_shaped(const GlyphShape& glyph, const ShapeLimits& limits = {});

/// Whether `glyph` has a zero's shape (see ShapeLimits).
bool zero_shaped(const GlyphShape& glyph, const ShapeLimits& limits = {});

/// The text of `reading`, as an engine read it on `line` (a binarised line image), with what
/// the glyphs' shapes clearly say instead:
/// - in a digit's place, a 6, 8 or 9 whose glyph has a zero's shape is 0, and a 0 (or O,
///   which the line's normalisation makes a 0 there) whose glyph's one hole sits well above
///   (below) its middle is 9 (6);
/// - in a cutter letter's place, an A whose glyph is a bar (no hole, narrow, as wide at its
///   top as at its foot), or whose box holds a dot and such a bar (the period and the I read
///   as one), is I, and an I (or l, or 1) much wider at its top than at its foot is
///   T; where a digit may stand too (a 1 where a stacked label's class decimal may, the third
///   of four or more lines: `.15`; the first character of the third line, its period not
///   read), only a glyph far wider at its top (`min_t_top_to_bottom_unsure`), for some fonts'
///   1 has a flag and no foot;
/// - at a word's opening below the class number (but a part's number, `v.1`), an O or 0
///   whose left side is a stem with square corners is D (a stacked decimal's 0, `.05`, is a
///   bowl).
/// A character's glyph is the one its box (`LineReading::character_boxes`) overlaps by at
/// least half (intersection over union); characters whose box falls on no single glyph (two
/// glyphs run together, or one split) are left as read, and so is the whole text of an
/// engine that gives no boxes. `line_index` is the line's place on the label, of
/// `line_count` lines. The cutter letter places are the first line's first character (the
/// class letters'), the third line's first, and, below the class number, a character after a
/// period that does not follow a part's word (`v.1`).
/// The digit places are the class number's line and, below it, every character but a word's
/// first (which may be a cutter's letter: G read as 6). The rest is left as read.
std::string undo_shape_misreads(const cv::Mat& line, const LineReading& reading, int line_index, int line_count,
                                const ShapeLimits& limits = {});

}  // namespace librarian::vision
