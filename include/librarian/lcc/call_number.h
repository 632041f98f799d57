#pragma once
/// @file
/// U.S. Library of Congress call numbers: parse, validate, print and order them the way
/// library systems do (solrmarc's LCCallNumber, lcsort and Library::CallNumber::LC).
///
/// A call number is: 1-3 class letters (never starting with I, O, W, X or Y); a class number
/// 1-9999 with an optional decimal; an optional date or ordinal in the class part ("1929",
/// "5th", "77TH", "32D"); up to three cutters (a letter and digits that sort as a decimal
/// fraction, so .I58 < .I6 and L299 < L3 < L31), each of which may be followed by a date (maps:
/// "G4364.C6 1922 .S3"); and trailing captions such as v.3, c.2, no.5 or a work number (op.12,
/// K.331, B.64, BWV 1007), each optionally followed by a date. Missing spaces and periods are
/// tolerated: "QA76.73.C15 1995" is "QA 76.73 .C15 1995". docs/call_numbers.md gives the rules
/// of LC's shelflisting practice that each form and each step of the order follows.

#include <compare>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "librarian/common/error.h"

namespace librarian::lcc {

/// A cutter: one letter and the digits after it, read as a decimal fraction.
struct Cutter {
  char letter = 'A';
  std::string digits;
  /// A date printed after this cutter and before the next one ("1922" in "G4364 .C6 1922
  /// .S3"); empty on most. The last cutter's date is CallNumber::year, never this. Dates
  /// here, in `year` and in captions are four digits, up to two letters and an optional
  /// range ("1995b", "2001eb", "1968-1971").
  std::string date;
  bool operator==(const Cutter&) const = default;
};

/// A trailing caption: a word and an optional number or range ("v.3", "c.2", "suppl.",
/// "v.1-2", "op.12", "K.331"), and the date that may follow its number ("op.12 1990").
struct ExtraPart {
  std::string word;  ///< lowercase, without its period: "v", "op", "k", "bwv"
  std::optional<long> number;
  std::string date;                            ///< "1990" after "op.12", "2004-2005" after "v.1-2"; often empty
  std::optional<long> through = std::nullopt;  ///< the last of a range: 2 in "v.1-2"; only with `number`
  bool operator==(const ExtraPart&) const = default;
};

/// A parsed call number. Build one with parse() or parse_or_throw().
struct CallNumber {
  std::string class_letters;    ///< "QA"
  int class_integer = 0;        ///< 76
  std::string class_decimal;    ///< "73" for 76.73; empty when there is none
  std::string class_date;       ///< a year or an ordinal in the class part ("1929", "5th"); often empty
  std::vector<Cutter> cutters;  ///< at most three (four in the shelflisting grammar, for maps)
  std::string year;             ///< the date after the last cutter: "1995", "1995b"; often empty
  std::vector<ExtraPart> extras;

  /// The canonical text: "QA76.73 .C15 S65 1995 v.3", "G4364 .C6 1922 .S3", "M1 .B2 K.331
  /// 1990". Ordinals and date letters print lowercase, work numbers as musicians write them
  /// (op., K., B., D., BWV). parse(canonical()) gives this back.
  std::string canonical() const;
  /// The four lines of a spine label: class letters; class number (with date); cutters; year
  /// (with the extra parts). Empty lines are kept, so there are always four.
  std::vector<std::string> label_lines() const;

  bool operator==(const CallNumber&) const = default;
};

/// Why a text is not a call number, and where (0-based character offset into the input).
struct ParseError {
  std::string reason;
  std::size_t position = 0;
};

/// The result of parse(): a call number or the error.
struct ParseResult {
  std::optional<CallNumber> value;
  ParseError error;
  bool ok() const { return value.has_value(); }
};

/// Which forms parse() accepts.
enum class Grammar {
  /// LC's shelflisting practice: every form above.
  shelflisting,
  /// The common form only, as this library read it before the forms of maps, ordinals and
  /// work numbers: no date between cutters, lowercase ordinals, no work numbers, no date
  /// after a caption. For callers that want nothing unusual.
  strict,
};

/// Parses `text` by `grammar`. Never throws.
ParseResult parse(std::string_view text, Grammar grammar = Grammar::shelflisting);

/// Thrown by parse_or_throw: an InputError whose message names the position.
class InvalidCallNumber : public InputError {
 public:
  InvalidCallNumber(const std::string& text, ParseError error);
  const ParseError& error() const { return error_; }

 private:
  ParseError error_;
};

/// Parses `text` or throws InvalidCallNumber("'<text>': <reason> at character N").
CallNumber parse_or_throw(std::string_view text, Grammar grammar = Grammar::shelflisting);

/// Shelf order: negative when a stands before b, zero when they share a place, positive after.
/// Element by element: class letters, class number, its decimal, the class date; then the
/// cutters and the dates among them as one sequence, where nothing files before a date and a
/// date before a cutter (so "G4364 .C6 1922 .S3" < "G4364 .C6 1950" < "G4364 .C6 .S3"); then
/// the captions, each by its word, its number and its date. "Nothing sorts before something"
/// at every level. On the strict grammar's forms this is the order it always was.
std::strong_ordering compare(const CallNumber& a, const CallNumber& b);

}  // namespace librarian::lcc
