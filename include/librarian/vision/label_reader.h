#pragma once
/// @file
/// Reading a segmented label (paper 000 section IV, paper 001 section 4.5): the label is
/// turned upright (a rotation by -alpha, eq. 13), binarised again on its own (the local
/// binarisation the papers propose), its text lines are found from the luminosity profile
/// perpendicular to AD, and each line is read alone with the characters its place allows
/// (letters, class number, cutters, year), then the whole is repaired against the LCC grammar.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "librarian/lcc/catalog_index.h"
#include "librarian/vision/label_segmentation.h"
#include "librarian/vision/ocr_engine.h"

namespace librarian::vision {

/// The constants of the reader. docs/vision.md ("Why the parameters have their values") gives
/// the evidence behind their values.
struct ReaderParameters {
  /// Heights, pixels, the upright label is scaled to before binarisation and OCR, so that text
  /// lines reach the size OCR engines are trained on; the next is tried while the reading
  /// stays below `accept_confidence` (engines are brittle to scale on small text). Each
  /// positive; at least one.
  std::vector<double> label_heights = {200.0, 260.0, 320.0};
  /// A reading at least this confident (0-1) is sure: it stops the retries (with a catalog,
  /// only when it reads an entry exactly). Above 1 (or infinite): no reading is sure.
  double accept_confidence = 0.8;
  /// Share of the label's width and height cut off each side (the paper's edge and the
  /// segmentation's boundary pixels); in [0, 0.5).
  double margin = 0.05;
  /// A text line is at least this share of the tallest line found, in height (lower bands
  /// are dust); in [0, 1].
  double min_line_fraction = 0.35;
  /// The label's own threshold is Otsu's times this: below 1 thins the strokes, which keeps
  /// the holes of small characters (0, 6, 8, 9) open. Positive.
  double threshold_factor = 0.85;
  /// Thresholds (times Otsu's) tried, at each height, when no reading at `threshold_factor`
  /// is sure (and, with a catalog, none matches an entry exactly): on low contrast or dark
  /// paper one threshold breaks strokes or fills holes that another keeps. The reading
  /// nearest to a catalog entry is kept; without a catalog, a sure reading stops the retries
  /// and stands, and when none is sure the call number read most, by the confidence summed
  /// over its readings, and its surest reading. Each positive; empty: no retries.
  std::vector<double> retry_threshold_factors = {1.0, 0.7};
  /// With a catalog, the retries stop at the first reading whose catalog entry leads the next
  /// entry by at least this edit cost (twice the catalog's own margin). At least 0.
  double catalog_stop_lead = 2.0;
  /// A reading that does not parse is repaired (lcc::repair_ocr) only up to this edit cost.
  /// Each unit halves the confidence, so a dearer repair could not be believed anyway.
  /// Positive.
  double repair_max_cost = 6.0;
  /// A line whose ink runs to a side of the label's inner part (the quad less the margin) is
  /// cut there: it is taken again from the label widened by this share of its width on each
  /// side, less the ink that reaches the band's edges (the label's side, the shelf behind).
  /// At least 0.
  double widened_line_share = 0.15;
  /// A line read with more characters than its glyphs hold (one glyph read twice) is
  /// believed half its confidence, so that another threshold or height reads it again. A
  /// glyph holds one character, or as many as fit its width, a character taken as this share
  /// of the tallest glyph's height wide (touching characters join into one glyph). Positive.
  double character_width = 0.8;
  /// White border, pixels, around each line passed to the engine; at least 0.
  int line_padding = 10;
  /// Below the class number, a gap between two characters the engine read as one word (its
  /// boxes) at least this share of the line's height is a space it did not read: a second
  /// cutter begins there, whose letter it may have read as a digit. Positive.
  double min_word_gap = 0.72;
  /// Without a catalog, the retries also stop once this many readings give the same call
  /// number, which the readings' agreement then chooses. At least 0; 0: only a sure reading
  /// stops them.
  int agreeing_readings = 0;
  /// Without a catalog, a label whose lines the first reading finds lower than this, pixels
  /// of the image read, is not read again at the other heights and thresholds: its text is
  /// too small for any of them (a closer view is what reads it: closer_look_distance). With a
  /// catalog the retries go on, since a garbled reading of small text may still land on the
  /// label's entry. At least 0; 0: every label is retried.
  double min_retry_text_height = 6.3;
};

/// The reader's parameters for a closer view (CloserLookParameters): there the engine's
/// confidence does not tell a wrong reading from a right one, so no reading stops the retries
/// on its own (`accept_confidence` infinite), and two readings that agree do
/// (`agreeing_readings` 2). A closer view is the last one, so its small text is retried too
/// (`min_retry_text_height` 0).
ReaderParameters closer_view_reader_parameters(ReaderParameters parameters = {});

/// What a label says, as read.
struct LabelReading {
  std::vector<std::string> lines;  ///< each text line as the engine read it, top first
  std::string raw;                 ///< the lines joined by spaces
  /// The call number in canonical form, when the repaired reading parses.
  std::optional<std::string> call_number;
  /// 0-1: the engine's confidence in its worst line, lowered by the repairs made.
  double confidence = 0.0;
  int repairs = 0;  ///< characters the grammar repair changed
  /// The evidence the confidence is weighed from: the engine's confidence in the worst line
  /// (0-1), its least confidence in one character (0-1), the grammar repair's edit cost (0:
  /// read as printed), and how many of the readings taken (each height and threshold tried)
  /// gave this call number.
  double engine_confidence = 0.0;
  double least_character_confidence = 0.0;
  double repair_cost = 0.0;
  int readings_taken = 0;
  int readings_agreeing = 0;
  /// 0-1: the probability that the reading is right, weighed from that evidence (as read, or
  /// against the catalog when one was given: vision/reading_confidence.h). Reported beside
  /// `confidence`; the reader's and the robot's decisions still take `confidence`.
  double probability = 0.0;
  /// The median height of its text lines in the image read, pixels (0: no line found).
  double text_height = 0.0;
  /// The catalog's entry the reading matched, when a catalog was given and one matched
  /// clearly (see lcc::CatalogIndex), and its edit cost.
  std::optional<std::string> catalog_entry;
  double catalog_cost = 0.0;
  /// On a stacked label whose third line may be the class number's decimal or the first
  /// cutter (".B4" for ".84"), the reading with it as the decimal; the catalog decides.
  std::optional<std::string> stacked_decimal;
  /// The catalog entry, else the canonical call number, else the raw text.
  const std::string& text() const { return catalog_entry ? *catalog_entry : call_number ? *call_number : raw; }
  /// The reading without the catalog: the canonical call number, else the raw text.
  const std::string& as_read() const { return call_number ? *call_number : raw; }
};

/// When a label's text is too small to read well, the camera comes closer to read it again.
/// The heights are in pixels of the video frame (the camera's decimated read-out); every
/// figure is positive.
struct CloserLookParameters {
  double min_text_height = 9.5;      ///< px: a label whose lines are lower is read again from closer
  double wanted_text_height = 11.0;  ///< px: the height the closer view brings its lines to
  double min_distance = 0.16;        ///< m: the closest the camera comes to the books
  double back_off = 0.04;            ///< m: how much farther a view the arm did not reach is tried again from
  /// m: where the closer view and the first disagree, how much nearer (farther, at the least
  /// distance) a second closer view is taken from, to break the tie
  double tie_step = 0.02;
};

/// The distance, m along the optical axis, to read again the label of `reading` from, now
/// read from `distance`: its lines brought to the wanted height (image size goes as one over
/// distance), no closer than the least distance; none when its lines are tall enough, or when
/// it would come no closer. A label where no call number was read (no line found, or none
/// that parses or can be repaired) is looked at from the least distance. `fineness`: how
/// many times finer than the video frame the image read was, each way (2 for a still of the
/// full read-out), for the reading's text heights are in its pixels.
/// @throws InputError for parameters or a distance that are not positive, or a fineness
///         below 1
std::optional<double> closer_look_distance(const LabelReading& reading, double distance,
                                           const CloserLookParameters& parameters = {}, int fineness = 1);

/// Of several readings of one label (from several views), the index of the one whose text as
/// read is nearest to the others', by their edit distances summed (the set median), each
/// weighed by the other reading's weight: where two agree they outvote a third, and of three
/// that all disagree the one between the other two stands. `weights` (one a reading, or none
/// for all alike) say how much each counts, such as the scale its view saw the label at, so
/// that a closer view outweighs a farther one. A reading that gave no call number may stand
/// but weighs nothing. A tie goes to `preferred`, when it is among the nearest, else to the
/// first of them.
/// @throws InputError for no readings, `preferred` out of range, or weights that are not one
///         a reading, or negative or not finite
std::size_t median_reading(const std::vector<LabelReading>& readings, std::size_t preferred,
                           const std::vector<double>& weights = {});

/// Angle alpha of a label (eq. 13), radians, positive when B is higher than A on screen.
double label_angle(const LabelQuad& label);

/// The label turned upright by -alpha and scaled to `height` pixels, 8-bit grey.
cv::Mat upright_label(const cv::Mat& grey, const LabelQuad& label, double height);

/// Text lines of a binarised upright label (text dark = 0, paper white = 255), as
/// [first, last) row bands, top first, from the count of dark pixels per row.
std::vector<std::pair<int, int>> find_text_lines(const cv::Mat& binary, double min_line_fraction);

/// The characters allowed on line `index` of a label with `count` lines.
std::string allowed_characters(int index, int count);

/// Reads labels with one OCR engine. Keeps a reference to the engine.
class LabelReader {
 public:
  /// @throws InputError for a `character_width` or `min_word_gap` that is not positive, or
  /// a negative `widened_line_share` or `min_retry_text_height`
  explicit LabelReader(OcrEngine& engine, ReaderParameters parameters = {});
  /// Reads `label` in `image` (8-bit grey or BGR).
  LabelReading read(const cv::Mat& image, const LabelQuad& label) const;
  const OcrEngine& engine() const { return engine_; }
  /// Reads against this catalog from now on (nullptr: none). Keeps the pointer.
  void set_catalog(const lcc::CatalogIndex* catalog) { catalog_ = catalog; }

 private:
  LabelReading read_at(const cv::Mat& grey, const LabelQuad& label, double height, double threshold_factor) const;
  /// Line `index` of `count` read with the characters of its place; read again with those of
  /// a rarer form (an ordinal, a work number, a caption) where the first reading's shape
  /// says its place was another's.
  LineReading read_line(const cv::Mat& line, int index, int count) const;
  /// The first of `count` lines: the class letters, or, where its glyphs hold more
  /// characters (`glyph_capacity`) than LC's three class letters, the letters and the class
  /// number printed on one line ("QA76.73", "QA 76.73"), returned as the two lines they
  /// stand for.
  std::vector<LineReading> read_first_line(const cv::Mat& line, long glyph_capacity, int count) const;
  std::optional<lcc::CatalogMatch> match_catalog(const LabelReading& reading) const;

  OcrEngine& engine_;
  ReaderParameters parameters_;
  const lcc::CatalogIndex* catalog_ = nullptr;
};

}  // namespace librarian::vision
