#pragma once
/// @file
/// Repair of call numbers read by OCR: from the text read and, where the engine gives them,
/// per-character alternatives, the valid call numbers the label could carry, ranked.

#include <cstddef>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "librarian/lcc/call_number.h"

namespace librarian::lcc {

/// One reading of one character with the engine's probability for it (0-1].
struct CharacterChoice {
  char character = '?';
  double probability = 1.0;
};

/// A valid call number the text could be. Lower cost is more likely.
struct RepairCandidate {
  CallNumber number;
  std::string text;   ///< the repaired text, before canonicalisation
  double cost = 0.0;  ///< sum of the changes' costs (negative log-likelihoods)
  int changes = 0;    ///< characters that differ from what was read
};

struct RepairOptions {
  std::size_t max_candidates = 10;
  /// Search budget: partial readings expanded before giving up (bounds time and memory on
  /// badly damaged readings, which then return what was found so far).
  std::size_t max_expansions = 50000;
  /// Readings dearer than this (before the plausibility costs) are not searched. A reading
  /// that parses nowhere near the text otherwise spends the whole budget (50 ms) proving it.
  double max_cost = std::numeric_limits<double>::infinity();
  /// Cost of replacing a character by one it is often confused with (5/S, 8/B, 2/Z, ...);
  /// the commonest pairs, 1/I and 0/O, cost half of it.
  double confusion_cost = 2.0;
  /// Cost of each possible character at an unreadable position ('_' or '?').
  double unknown_cost = 2.5;
  /// Added for each date (the year, a date after a cutter or a caption) not between 1450 and
  /// 2100, and each work number beyond its thematic catalogue's last (K. 626, B. 206,
  /// D. 998, BWV and S. 1128): such labels are rare.
  double implausible_year_cost = 3.0;
  /// Added once to a reading that parses only in the shelflisting grammar, not in the common
  /// form (Grammar::strict): a date between cutters, a work number, a fourth cutter, ... A
  /// general collection holds few; half the cheapest confusion, so that a clean reading of
  /// one still beats a common form one confusion away ("1922" read as the cutter "I922").
  double rare_form_cost = 0.5;
  /// Added for each cutter letter glued to the digits before it ("2I1"), which labels do not
  /// print: it is more often a misread digit.
  double glued_cutter_cost = 1.5;
};

/// The valid call numbers `read` could be, cheapest first (ties in text order), one per
/// distinct call number. An unreadable letter or digit leaves ties that only outside
/// knowledge (the catalog, the neighbours on the shelf) can break; callers rank those. `choices[i]`, when given and not empty, lists what the engine saw at
/// character i of `read`; otherwise the character read is taken, with its usual confusions.
/// Unreadable characters are '_' or '?'. An empty result means nothing valid is near.
std::vector<RepairCandidate> repair_ocr(std::string_view read,
                                        const std::vector<std::vector<CharacterChoice>>& choices = {},
                                        const RepairOptions& options = {});

}  // namespace librarian::lcc
