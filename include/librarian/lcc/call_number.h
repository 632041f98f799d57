#pragma once
/// @file
/// U.S. Library of Congress call numbers: parse, validate, print and order them the way
/// library systems do (solrmarc's LCCallNumber, lcsort and Library::CallNumber::LC).
///
/// A call number is: 1-3 class letters (never starting with I, O, W, X or Y); a class number
/// 1-9999 with an optional decimal; an optional date or ordinal in the class part; up to
/// three cutters (a letter and digits that sort as a decimal fraction, so .I58 < .I6 and
/// L299 < L3 < L31); an optional year; and trailing parts such as v.3 or c.2 (v.3 < v.10).
/// Missing spaces and periods are tolerated: "QA76.73.C15 1995" is "QA 76.73 .C15 1995".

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
  bool operator==(const Cutter&) const = default;
};

/// A trailing part: a word and an optional number ("v.3", "c.2", "suppl.").
struct ExtraPart {
  std::string word;  ///< lowercase, without its period
  std::optional<long> number;
  bool operator==(const ExtraPart&) const = default;
};

/// A parsed call number. Build one with parse() or parse_or_throw().
struct CallNumber {
  std::string class_letters;    ///< "QA"
  int class_integer = 0;        ///< 76
  std::string class_decimal;    ///< "73" for 76.73; empty when there is none
  std::string class_date;       ///< a year or an ordinal in the class part ("1929", "5th"); often empty
  std::vector<Cutter> cutters;  ///< at most three
  std::string year;             ///< "1995", "1995b"; often empty
  std::vector<ExtraPart> extras;

  /// The canonical text: "QA76.73 .C15 S65 1995 v.3". parse(canonical()) gives this back.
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

/// Parses `text`. Never throws.
ParseResult parse(std::string_view text);

/// Thrown by parse_or_throw: an InputError whose message names the position.
class InvalidCallNumber : public InputError {
 public:
  InvalidCallNumber(const std::string& text, ParseError error);
  const ParseError& error() const { return error_; }

 private:
  ParseError error_;
};

/// Parses `text` or throws InvalidCallNumber("'<text>': <reason> at character N").
CallNumber parse_or_throw(std::string_view text);

/// Shelf order: negative when a stands before b, zero when they share a place, positive after.
/// "Nothing sorts before something" at every level.
std::strong_ordering compare(const CallNumber& a, const CallNumber& b);

}  // namespace librarian::lcc
