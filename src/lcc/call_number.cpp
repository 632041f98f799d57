#include "librarian/lcc/call_number.h"

#include <algorithm>
#include <cctype>

namespace librarian::lcc {
namespace {

bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_upper(char c) { return c >= 'A' && c <= 'Z'; }
bool is_lower(char c) { return c >= 'a' && c <= 'z'; }
bool is_letter(char c) { return is_upper(c) || is_lower(c); }
char upper(char c) { return is_lower(c) ? static_cast<char>(c - 'a' + 'A') : c; }
char lower(char c) { return is_upper(c) ? static_cast<char>(c - 'A' + 'a') : c; }

struct Failure {
  ParseError error;
};

// a cursor over the text with the grammar's pieces; errors throw Failure, caught in parse()
class Parser {
 public:
  explicit Parser(std::string_view text) : text_(text) {}

  CallNumber run() {
    CallNumber number;
    skip_spaces();
    class_letters(number);
    skip_spaces();
    class_number(number);
    while (true) {
      skip_spaces();
      if (at_end()) break;
      if (after_year_ && peek() == '.' && is_letter(peek(1))) fail("a cutter cannot follow the year");
      if (starts_cutter()) {
        cutter(number);
      } else if (is_digit(peek())) {
        date_or_year(number);
      } else if (is_letter(peek())) {
        extra(number);
      } else if (peek() == '.' && pos_ + 1 == text_.size()) {
        ++pos_;  // a final period, as some catalogues print it
      } else {
        fail(std::string("unexpected character '") + peek() + "'");
      }
    }
    return number;
  }

 private:
  [[noreturn]] void fail(const std::string& reason) const { fail_at(reason, pos_); }
  [[noreturn]] void fail_at(const std::string& reason, std::size_t at) const { throw Failure{{reason, at}}; }
  bool at_end() const { return pos_ >= text_.size(); }
  char peek(std::size_t ahead = 0) const { return pos_ + ahead < text_.size() ? text_[pos_ + ahead] : '\0'; }
  void skip_spaces() {
    while (!at_end() && (peek() == ' ' || peek() == '\t')) ++pos_;
  }
  std::string digits() {
    std::string run;
    while (is_digit(peek())) run += text_[pos_++];
    return run;
  }

  void class_letters(CallNumber& number) {
    if (!is_letter(peek())) fail(at_end() ? "empty call number" : "expected class letters (A-Z)");
    const std::size_t start = pos_;
    while (is_letter(peek())) number.class_letters += upper(text_[pos_++]);
    if (number.class_letters.size() > 3) fail_at("more than three class letters", start + 3);
    if (std::string_view("IOWXY").find(number.class_letters[0]) != std::string_view::npos) {
      fail_at(std::string("class letters cannot start with ") + number.class_letters[0], start);
    }
  }

  void class_number(CallNumber& number) {
    if (!is_digit(peek())) fail("expected a class number (1-9999) after the class letters");
    const std::size_t start = pos_;
    const std::string integer = digits();
    if (integer.size() > 4) fail_at("class number over 9999", start);
    if (integer[0] == '0') fail_at("class number starts with 0 (it must be 1-9999)", start);
    number.class_integer = std::stoi(integer);
    if (peek() == '.' && is_digit(peek(1))) {
      ++pos_;
      number.class_decimal = digits();
    }
  }

  // a cutter starts with an optional period and a letter followed by a digit; a lowercase
  // letter only counts after a period ("v3" is a volume, ".c15" a cutter)
  bool starts_cutter() const {
    if (after_year_) return false;  // past the year only parts follow ("V3" is volume 3)
    if (peek() == '.') return is_letter(peek(1)) && is_digit(peek(2));
    return is_upper(peek()) && is_digit(peek(1));
  }

  void cutter(CallNumber& number) {
    if (!number.year.empty()) fail("a cutter cannot follow the year");
    if (!number.extras.empty()) fail("a cutter cannot follow " + number.extras.back().word);
    if (number.cutters.size() == 3) fail("more than three cutters");
    if (peek() == '.') ++pos_;
    Cutter c;
    c.letter = upper(text_[pos_++]);
    c.digits = digits();
    number.cutters.push_back(std::move(c));
  }

  bool cutter_follows(std::size_t from) const {
    Parser ahead(text_);
    ahead.pos_ = from;
    while (!ahead.at_end()) {
      ahead.skip_spaces();
      if (ahead.starts_cutter()) return true;
      while (!ahead.at_end() && ahead.peek() != ' ' && ahead.peek() != '.') ++ahead.pos_;
      if (ahead.peek() == '.' && !ahead.starts_cutter()) ++ahead.pos_;
    }
    return false;
  }

  void date_or_year(CallNumber& number) {
    const std::size_t start = pos_;
    std::string run = digits();
    std::string suffix;
    while (is_lower(peek())) suffix += text_[pos_++];
    // LC writes 2d and 3d as well as 2nd and 3rd
    const bool ordinal =
        run.size() <= 3 && (suffix == "st" || suffix == "nd" || suffix == "rd" || suffix == "th" || suffix == "d");
    if (!number.year.empty() || !number.extras.empty()) fail_at("unexpected number " + run + suffix, start);
    // a date before the first cutter belongs to the class part
    if (number.cutters.empty() && number.class_date.empty() && (ordinal || cutter_follows(pos_))) {
      if (!ordinal && run.size() != 4) fail_at("a date in the class part has four digits or an ordinal", start);
      if (run.size() > 4) fail_at("an ordinal in the class part has at most four digits", start);
      number.class_date = run + suffix;
      return;
    }
    if (run.size() != 4) fail_at("a year has four digits, got '" + run + "'", start);
    if (suffix.size() > 1) fail_at("a year may end in one letter, got '" + suffix + "'", start + 4);
    number.year = run + suffix;
    after_year_ = true;
  }

  void extra(CallNumber& number) {
    const std::size_t start = pos_;
    ExtraPart part;
    while (is_letter(peek())) part.word += lower(text_[pos_++]);
    constexpr std::string_view kParts[] = {"v",  "vol", "c",  "cop", "copy", "pt",    "no",    "nos",  "suppl",
                                           "bk", "ser", "ed", "t",   "fasc", "index", "atlas", "disc", "ref"};
    if (std::find(std::begin(kParts), std::end(kParts), part.word) == std::end(kParts)) {
      fail_at("'" + part.word + "' is not a call-number part (v., c., pt., no., suppl., ...)", start);
    }
    if (peek() == '.') ++pos_;
    skip_spaces();
    if (is_digit(peek())) {
      const std::string run = digits();
      if (run.size() > 9) fail_at("number in '" + part.word + "' is too long", start);
      part.number = std::stol(run);
    }
    number.extras.push_back(std::move(part));
  }

  std::string_view text_;
  std::size_t pos_ = 0;
  bool after_year_ = false;
};

std::string_view trim_zeros(std::string_view digits) {
  while (!digits.empty() && digits.back() == '0') digits.remove_suffix(1);
  return digits;
}

// "nothing before something", then the values
std::strong_ordering compare_optional_text(std::string_view a, std::string_view b) { return a.compare(b) <=> 0; }

// a class date or year: its number, then any letters after it
std::strong_ordering compare_dates(const std::string& a, const std::string& b) {
  if (a.empty() || b.empty()) return !a.empty() <=> !b.empty();
  const auto split = [](const std::string& s) {
    std::size_t i = 0;
    while (i < s.size() && is_digit(s[i])) ++i;
    return std::pair<long, std::string_view>(std::stol(s.substr(0, i)), std::string_view(s).substr(i));
  };
  const auto [na, sa] = split(a);
  const auto [nb, sb] = split(b);
  if (na != nb) return na <=> nb;
  return sa.compare(sb) <=> 0;
}

}  // namespace

InvalidCallNumber::InvalidCallNumber(const std::string& text, ParseError error)
    : InputError("'" + text + "': " + error.reason + " at character " + std::to_string(error.position + 1)),
      error_(std::move(error)) {}

ParseResult parse(std::string_view text) {
  ParseResult result;
  try {
    result.value = Parser(text).run();
  } catch (const Failure& failure) {
    result.error = failure.error;
  }
  return result;
}

CallNumber parse_or_throw(std::string_view text) {
  ParseResult result = parse(text);
  if (!result.ok()) throw InvalidCallNumber(std::string(text), result.error);
  return std::move(*result.value);
}

std::string CallNumber::canonical() const {
  std::string text = class_letters + std::to_string(class_integer);
  if (!class_decimal.empty()) text += "." + class_decimal;
  if (!class_date.empty()) text += " " + class_date;
  for (std::size_t i = 0; i < cutters.size(); ++i) {
    text += i == 0 ? " ." : " ";
    text += cutters[i].letter + cutters[i].digits;
  }
  if (!year.empty()) text += " " + year;
  for (const ExtraPart& part : extras) {
    text += " " + part.word + ".";
    if (part.number) text += std::to_string(*part.number);
  }
  return text;
}

std::vector<std::string> CallNumber::label_lines() const {
  std::string number = std::to_string(class_integer);
  if (!class_decimal.empty()) number += "." + class_decimal;
  if (!class_date.empty()) number += " " + class_date;
  std::string cutter_line;
  for (std::size_t i = 0; i < cutters.size(); ++i) {
    cutter_line += i == 0 ? "." : " ";
    cutter_line += cutters[i].letter + cutters[i].digits;
  }
  std::string last = year;
  for (const ExtraPart& part : extras) {
    last += (last.empty() ? "" : " ") + part.word + ".";
    if (part.number) last += std::to_string(*part.number);
  }
  return {class_letters, number, cutter_line, last};
}

std::strong_ordering compare(const CallNumber& a, const CallNumber& b) {
  if (auto c = compare_optional_text(a.class_letters, b.class_letters); c != 0) return c;
  if (a.class_integer != b.class_integer) return a.class_integer <=> b.class_integer;
  if (auto c = compare_optional_text(trim_zeros(a.class_decimal), trim_zeros(b.class_decimal)); c != 0) return c;
  if (auto c = compare_dates(a.class_date, b.class_date); c != 0) return c;
  for (std::size_t i = 0; i < 3; ++i) {
    const bool has_a = i < a.cutters.size(), has_b = i < b.cutters.size();
    if (!has_a || !has_b) {
      if (has_a != has_b) return has_a <=> has_b;
      break;
    }
    if (a.cutters[i].letter != b.cutters[i].letter) return a.cutters[i].letter <=> b.cutters[i].letter;
    if (auto c = compare_optional_text(trim_zeros(a.cutters[i].digits), trim_zeros(b.cutters[i].digits)); c != 0)
      return c;
  }
  if (auto c = compare_dates(a.year, b.year); c != 0) return c;
  const std::size_t common = std::min(a.extras.size(), b.extras.size());
  for (std::size_t i = 0; i < common; ++i) {
    if (auto c = a.extras[i].word.compare(b.extras[i].word) <=> 0; c != 0) return c;
    const long na = a.extras[i].number.value_or(-1), nb = b.extras[i].number.value_or(-1);
    if (na != nb) return na <=> nb;
  }
  return a.extras.size() <=> b.extras.size();
}

}  // namespace librarian::lcc
