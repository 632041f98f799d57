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

// captions of the common form, and the work numbers of music (opus and thematic catalogues:
// Koechel, Burghauser, Deutsch, Bach-Werke-Verzeichnis), which need their number
constexpr std::string_view kCaptions[] = {"v",  "vol", "c",  "cop", "copy", "pt",    "no",    "nos",  "suppl",
                                          "bk", "ser", "ed", "t",   "fasc", "index", "atlas", "disc", "ref"};
// captions of the shelflisting grammar: other languages' volume and issue words (Band,
// Heft, Nummer, Jahrgang, Abteilung, vypusk), sections and map sheets
constexpr std::string_view kMoreCaptions[] = {"bd", "heft", "nr", "jahrg", "abt", "vyp", "sect", "sheet"};
// the work numbers of music: opus and thematic catalogues (Koechel, Burghauser, Deutsch,
// Schmieder's BWV and his S.); each needs its number
constexpr std::string_view kWorkNumbers[] = {"op", "k", "b", "d", "bwv", "s"};

template <std::size_t N>
bool listed(const std::string_view (&words)[N], std::string_view word) {
  return std::find(std::begin(words), std::end(words), word) != std::end(words);
}

bool is_ordinal_suffix(std::string_view suffix) {
  // LC writes 2d and 3d as well as 2nd and 3rd
  return suffix == "st" || suffix == "nd" || suffix == "rd" || suffix == "th" || suffix == "d";
}

// "5th", "32d", "101st": digits (at most three) and an ordinal's suffix
bool is_ordinal(std::string_view text) {
  std::size_t digits = 0;
  while (digits < text.size() && is_digit(text[digits])) ++digits;
  return digits > 0 && digits <= 3 && is_ordinal_suffix(text.substr(digits));
}

// a cursor over the text with the grammar's pieces; errors throw Failure, caught in parse()
class Parser {
 public:
  Parser(std::string_view text, Grammar grammar) : text_(text), shelflisting_(grammar == Grammar::shelflisting) {}

  CallNumber run() {
    CallNumber number;
    skip_spaces();
    class_letters(number);
    skip_spaces();
    class_number(number);
    while (true) {
      skip_spaces();
      if (at_end()) break;
      if (!shelflisting_ && after_year_ && peek() == '.' && is_letter(peek(1))) fail("a cutter cannot follow the year");
      if (shelflisting_ && peek() == ',' && (peek(1) == ' ' || pos_ + 1 == text_.size())) {
        ++pos_;  // "op. 66, 2007", "vol. 33, no. 4": a comma between parts is a space
      } else if (starts_cutter()) {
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
    // the look ahead that took a date for the class part's saw a cutter that a date before
    // it made a caption ("QA76 1922 1999 C61": copy 61)
    if (number.cutters.empty() && !number.class_date.empty() && !is_ordinal(number.class_date)) {
      fail_at("a date in the class part needs a cutter after it", class_date_at_);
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
  // letter only counts after a period ("v3" is a volume, ".c15" a cutter). Past a date, the
  // strict grammar takes only parts; the full one takes a cutter (maps: "1922 .S3", "1863 W5")
  // except V, C and T with digits, which stay volume, copy and tome ("1995 V3")
  bool starts_cutter() const {
    if (peek() == '.') return (!after_year_ || shelflisting_) && is_letter(peek(1)) && is_digit(peek(2));
    if (!is_upper(peek()) || !is_digit(peek(1))) return false;
    if (!after_year_) return true;
    return shelflisting_ && std::string_view("VCT").find(peek()) == std::string_view::npos;
  }

  void cutter(CallNumber& number) {
    if (!number.year.empty() && (!shelflisting_ || number.cutters.empty())) fail("a cutter cannot follow the year");
    if (!number.extras.empty()) fail("a cutter cannot follow " + number.extras.back().word);
    // LC's call numbers hold three; maps' add a fourth (an item cutter after subject ones)
    if (number.cutters.size() == (shelflisting_ ? 4u : 3u))
      fail(shelflisting_ ? "more than four cutters" : "more than three cutters");
    // the date read as the year belongs to the cutter before this one
    if (!number.year.empty()) number.cutters.back().date = std::move(number.year);
    number.year.clear();
    after_year_ = false;
    if (peek() == '.') ++pos_;
    Cutter c;
    c.letter = upper(text_[pos_++]);
    c.digits = digits();
    number.cutters.push_back(std::move(c));
  }

  bool cutter_follows(std::size_t from) const {
    Parser ahead(text_, Grammar::strict);
    ahead.pos_ = from;
    while (!ahead.at_end()) {
      ahead.skip_spaces();
      if (ahead.starts_cutter()) return true;
      while (!ahead.at_end() && ahead.peek() != ' ' && ahead.peek() != '.') ++ahead.pos_;
      if (ahead.peek() == '.' && !ahead.starts_cutter()) ++ahead.pos_;
    }
    return false;
  }

  // letters glued to a number: an ordinal's or a date's suffix. The strict grammar takes
  // lowercase ones; the full one any case, unless a digit or a period and a digit follow
  // them (then they begin a cutter or a caption: "1922S3", "2I1", "1995B.64"; in "28TH.M3"
  // the period begins the cutter)
  std::string number_suffix() {
    const auto takes = [this](char c) { return shelflisting_ ? is_letter(c) : is_lower(c); };
    std::size_t end = pos_;
    while (end < text_.size() && takes(text_[end])) ++end;
    const auto at = [this](std::size_t i) { return i < text_.size() ? text_[i] : '\0'; };
    if (shelflisting_ && (is_digit(at(end)) || (at(end) == '.' && is_digit(at(end + 1))))) return "";
    std::string suffix;
    for (; pos_ < end; ++pos_) suffix += lower(text_[pos_]);
    return suffix;
  }

  // the rest of a date that spans years: "-1971", "/1962", "/76", "-1913/1915"
  std::string date_range() {
    std::string range;
    while (shelflisting_ && (peek() == '-' || peek() == '/') && is_digit(peek(1))) {
      range += text_[pos_++];
      range += digits();
      while (is_lower(peek())) range += text_[pos_++];
    }
    return range;
  }

  void date_or_year(CallNumber& number) {
    const std::size_t start = pos_;
    std::string run = digits();
    const std::string suffix = number_suffix();
    const bool ordinal = is_ordinal(run + suffix);
    if (shelflisting_ && !number.extras.empty()) return caption_date(number, run, suffix, start);
    if (!number.year.empty() || !number.extras.empty()) fail_at("unexpected number " + run + suffix, start);
    // a date before the first cutter belongs to the class part
    if (number.cutters.empty() && number.class_date.empty() && (ordinal || cutter_follows(pos_))) {
      if (!ordinal && run.size() != 4) fail_at("a date in the class part has four digits or an ordinal", start);
      if (run.size() > 4) fail_at("an ordinal in the class part has at most four digits", start);
      number.class_date = run + suffix;
      class_date_at_ = start;
      return;
    }
    number.year = date(run, suffix, start);
    after_year_ = true;
  }

  // a date: four digits, a letter or two ("1995b"; "2001eb", an electronic copy, in the
  // shelflisting grammar only), and a range after them
  std::string date(const std::string& run, const std::string& suffix, std::size_t start) {
    if (run.size() != 4) fail_at("a year has four digits, got '" + run + "'", start);
    if (suffix.size() > (shelflisting_ ? 2u : 1u)) {
      fail_at(
          std::string("a year may end in ") + (shelflisting_ ? "two letters" : "one letter") + ", got '" + suffix + "'",
          start + 4);
    }
    return run + suffix + date_range();
  }

  // a date after a caption's number ("op.12 1990", "v.3 1995")
  void caption_date(CallNumber& number, const std::string& run, const std::string& suffix, std::size_t start) {
    ExtraPart& part = number.extras.back();
    if (!part.number || !part.date.empty()) fail_at("unexpected number " + run + suffix, start);
    part.date = date(run, suffix, start);
  }

  void extra(CallNumber& number) {
    const std::size_t start = pos_;
    ExtraPart part;
    while (is_letter(peek())) part.word += lower(text_[pos_++]);
    const bool caption = listed(kCaptions, part.word) || (shelflisting_ && listed(kMoreCaptions, part.word));
    const bool work = shelflisting_ && listed(kWorkNumbers, part.word);
    if (!caption && !work) {
      fail_at("'" + part.word + "' is not a call-number part (v., c., pt., no., suppl., op., K., ...)", start);
    }
    if (peek() == '.') ++pos_;
    skip_spaces();
    if (is_digit(peek())) {
      const std::string run = digits();
      if (run.size() > 9) fail_at("number in '" + part.word + "' is too long", start);
      part.number = std::stol(run);
      if (shelflisting_ && (peek() == '-' || peek() == '/') && is_digit(peek(1))) {
        ++pos_;  // a range of volumes or issues: "v.1-2", "no.243-271", "V.6/10"
        const std::string last = digits();
        if (last.size() > 9) fail_at("number in '" + part.word + "' is too long", start);
        part.through = std::stol(last);
      }
    } else if (work) {
      fail_at("the work number '" + part.word + "' needs its number", start);
    }
    number.extras.push_back(std::move(part));
  }

  std::string_view text_;
  std::size_t pos_ = 0;
  bool shelflisting_ = true;
  bool after_year_ = false;
  std::size_t class_date_at_ = 0;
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

ParseResult parse(std::string_view text, Grammar grammar) {
  ParseResult result;
  try {
    result.value = Parser(text, grammar).run();
  } catch (const Failure& failure) {
    result.error = failure.error;
  }
  return result;
}

CallNumber parse_or_throw(std::string_view text, Grammar grammar) {
  ParseResult result = parse(text, grammar);
  if (!result.ok()) throw InvalidCallNumber(std::string(text), result.error);
  return std::move(*result.value);
}

namespace {

// the cutters and the dates among them: ".C6 1922 .S3"; a cutter after a date keeps its
// period, so that "1995 .C2" is not read as copy 2
std::string cutter_text(const std::vector<Cutter>& cutters) {
  std::string text;
  for (std::size_t i = 0; i < cutters.size(); ++i) {
    if (i > 0) text += " ";
    if (i == 0 || !cutters[i - 1].date.empty()) text += ".";
    text += cutters[i].letter + cutters[i].digits;
    if (!cutters[i].date.empty()) text += " " + cutters[i].date;
  }
  return text;
}

// a caption as catalogues print it: "v.3", "op.12", "K.331", "BWV 1007", then its date
std::string caption_text(const ExtraPart& part) {
  std::string text;
  if (part.word == "bwv") {
    text = "BWV ";
  } else if (part.word == "k" || part.word == "b" || part.word == "d") {
    text = std::string(1, upper(part.word[0])) + ".";
  } else {
    text = part.word + ".";
  }
  if (part.number) text += std::to_string(*part.number);
  if (part.through) {
    text.push_back('-');
    text.append(std::to_string(*part.through));
  }
  if (!part.date.empty()) text += " " + part.date;
  return text;
}

std::string year_and_captions(const CallNumber& number) {
  std::string text = number.year;
  for (const ExtraPart& part : number.extras) {
    if (!text.empty()) text.push_back(' ');
    text.append(caption_text(part));
  }
  return text;
}

}  // namespace

std::string CallNumber::canonical() const {
  std::string text = class_letters + std::to_string(class_integer);
  if (!class_decimal.empty()) text += "." + class_decimal;
  if (!class_date.empty()) text += " " + class_date;
  for (const std::string& part : {cutter_text(cutters), year_and_captions(*this)}) {
    if (part.empty()) continue;
    text.push_back(' ');
    text.append(part);
  }
  return text;
}

std::vector<std::string> CallNumber::label_lines() const {
  std::string number = std::to_string(class_integer);
  if (!class_decimal.empty()) number += "." + class_decimal;
  if (!class_date.empty()) number += " " + class_date;
  return {class_letters, number, cutter_text(cutters), year_and_captions(*this)};
}

namespace {

// one element of the sequence of cutters and dates after the class part
struct Element {
  const Cutter* cutter = nullptr;  ///< a cutter, or else
  const std::string* date = nullptr;
};

std::vector<Element> cutters_and_dates(const CallNumber& number) {
  std::vector<Element> elements;
  for (const Cutter& cutter : number.cutters) {
    elements.push_back({&cutter, nullptr});
    if (!cutter.date.empty()) elements.push_back({nullptr, &cutter.date});
  }
  if (!number.year.empty()) elements.push_back({nullptr, &number.year});
  return elements;
}

// nothing before a date, a date before a cutter; dates chronologically, cutters as decimals
std::strong_ordering compare_elements(const std::vector<Element>& a, const std::vector<Element>& b) {
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    const bool cutter_a = a[i].cutter != nullptr, cutter_b = b[i].cutter != nullptr;
    if (cutter_a != cutter_b) return cutter_a <=> cutter_b;
    if (!cutter_a) {
      if (auto c = compare_dates(*a[i].date, *b[i].date); c != 0) return c;
      continue;
    }
    if (a[i].cutter->letter != b[i].cutter->letter) return a[i].cutter->letter <=> b[i].cutter->letter;
    if (auto c = compare_optional_text(trim_zeros(a[i].cutter->digits), trim_zeros(b[i].cutter->digits)); c != 0)
      return c;
  }
  return a.size() <=> b.size();
}

// captions, each by its word and number, then the date after it: nothing before a date, a
// date before the next caption ("op.59 1990" < "op.59 no.1")
std::strong_ordering compare_captions(const std::vector<ExtraPart>& a, const std::vector<ExtraPart>& b) {
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    if (auto c = a[i].word.compare(b[i].word) <=> 0; c != 0) return c;
    const long na = a[i].number.value_or(-1), nb = b[i].number.value_or(-1);
    if (na != nb) return na <=> nb;
    const long ta = a[i].through.value_or(-1), tb = b[i].through.value_or(-1);
    if (ta != tb) return ta <=> tb;
    const bool dated_a = !a[i].date.empty(), dated_b = !b[i].date.empty();
    if (dated_a && dated_b) {
      if (auto c = compare_dates(a[i].date, b[i].date); c != 0) return c;
    } else if (dated_a != dated_b) {
      // the date against what follows the other's caption: nothing, or another caption
      const bool caption_follows = dated_a ? i + 1 < b.size() : i + 1 < a.size();
      const std::strong_ordering a_first =
          caption_follows == dated_a ? std::strong_ordering::less : std::strong_ordering::greater;
      return a_first;
    }
  }
  return a.size() <=> b.size();
}

}  // namespace

std::strong_ordering compare(const CallNumber& a, const CallNumber& b) {
  if (auto c = compare_optional_text(a.class_letters, b.class_letters); c != 0) return c;
  if (a.class_integer != b.class_integer) return a.class_integer <=> b.class_integer;
  if (auto c = compare_optional_text(trim_zeros(a.class_decimal), trim_zeros(b.class_decimal)); c != 0) return c;
  if (auto c = compare_dates(a.class_date, b.class_date); c != 0) return c;
  if (auto c = compare_elements(cutters_and_dates(a), cutters_and_dates(b)); c != 0) return c;
  return compare_captions(a.extras, b.extras);
}

}  // namespace librarian::lcc
