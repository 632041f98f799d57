#pragma once
/// @file
/// The probability that a label reading is right, from the evidence of how it was read (the
/// engine's confidences, the grammar's repair, the agreement of the readings taken, the text's
/// size, the catalog's match): a logistic model, one for readings as read and one for
/// readings against a catalog, fitted on scored readings of the development label styles
/// (`eval-vision --readings`, `librarian calibrate-confidence`; docs/vision.md, The reading's
/// probability).

#include <array>
#include <string>
#include <vector>

namespace librarian::vision {

struct LabelReading;

/// The evidence of one reading, as the model weighs it.
struct ReadingEvidence {
  double engine_confidence = 0.0;           ///< 0-1, the engine's confidence in the worst line
  double least_character_confidence = 0.0;  ///< 0-1, its least confidence in one character
  double repair_cost = 0.0;                 ///< the grammar repair's edit cost (0: read as printed)
  int readings_taken = 0;                   ///< readings at each height and threshold tried
  int readings_agreeing = 0;                ///< of them, those that gave the same call number
  double text_height = 0.0;                 ///< px in the image read
  bool catalog_matched = false;             ///< a catalog entry was matched
  double catalog_cost = 0.0;                ///< its edit cost
};

/// The evidence of `reading`.
ReadingEvidence evidence_of(const LabelReading& reading);

/// How many terms the model weighs (its features, the bias first).
inline constexpr std::size_t kConfidenceTerms = 9;

/// The model's terms of `evidence`: 1 (the bias), the engine's confidence, its least
/// character confidence, the repair cost (at most 6), the share of readings agreeing, one
/// over the readings taken, the text height's logarithm (at least 1 px), whether a catalog
/// entry matched, and its cost (at most 6).
std::array<double, kConfidenceTerms> confidence_terms(const ReadingEvidence& evidence);

/// A logistic model: p = 1 / (1 + exp(-w . terms)).
struct ConfidenceModel {
  std::array<double, kConfidenceTerms> weights{};
  /// The probability that a reading of this evidence is right (0-1).
  double probability(const ReadingEvidence& evidence) const;
};

/// The built-in models, fitted on the development styles (docs/vision.md gives the fit).
const ConfidenceModel& as_read_confidence_model();
const ConfidenceModel& with_catalog_confidence_model();

/// One scored reading: its evidence and whether it was right.
struct ScoredEvidence {
  ReadingEvidence evidence;
  bool right = false;
};

/// The model of most likelihood for `samples`, with an L2 penalty `ridge` (at least 0) on
/// every weight but the bias, by Newton's method.
/// @throws InputError when there are no samples or `ridge` is negative.
ConfidenceModel fit_confidence_model(const std::vector<ScoredEvidence>& samples, double ridge = 1.0);

}  // namespace librarian::vision
