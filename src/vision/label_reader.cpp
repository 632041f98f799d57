#include "librarian/vision/label_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string_view>

#include "librarian/common/error.h"
#include "librarian/common/units.h"
#include "librarian/lcc/call_number.h"
#include "librarian/lcc/ocr_repair.h"
#include "librarian/vision/glyph_shape.h"
#include "librarian/vision/reading_confidence.h"

namespace librarian::vision {
namespace {

constexpr const char* kLetters = "ABCDEFGHIJKLMNOPQRSTUVWXYZ";
constexpr const char* kClassNumber = "0123456789.";
constexpr const char* kCutters = ".ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
constexpr const char* kLastLine = "0123456789.abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ";
// a class number with an ordinal after it ("570.3 77th"), or an ordinal on its own line
constexpr const char* kOrdinal = "0123456789.dhnrstDHNRST";

cv::Mat to_grey(const cv::Mat& image) {
  if (image.empty()) throw InputError("label reading: empty image");
  if (image.type() == CV_8UC1) return image;
  if (image.type() == CV_8UC3) {
    cv::Mat grey;
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
    return grey;
  }
  throw InputError("label reading: the image must be 8-bit grey or BGR");
}

// a text band's rows with a sixth of its height (one row at least) above and below, within
// an image of `rows` rows
std::pair<int, int> padded_rows(std::pair<int, int> band, int rows) {
  const int pad = std::max(1, (band.second - band.first) / 6);
  return {std::max(0, band.first - pad), std::min(rows, band.second + pad)};
}

// a line's dark extent across, with padding, as the engine wants it
cv::Mat line_image(const cv::Mat& binary, std::pair<int, int> rows, int padding) {
  const auto [top, bottom] = padded_rows(rows, binary.rows);
  cv::Mat band = binary.rowRange(top, bottom);
  int left = band.cols, right = -1;
  for (int c = 0; c < band.cols; ++c) {
    if (band.rows - cv::countNonZero(band.col(c)) > 0) {
      left = std::min(left, c);
      right = c;
    }
  }
  if (right < left) return {};
  cv::Mat line;
  cv::copyMakeBorder(band.colRange(left, right + 1), line, padding, padding, padding, padding, cv::BORDER_CONSTANT,
                     255);
  return line;
}

// the reading with a space where the engine's boxes leave a gap of at least `min_gap` line
// heights between two characters (ReaderParameters::min_word_gap); a space has confidence 1
// and no box, as the engines give them
LineReading with_word_spaces(const LineReading& read, int line_height, double min_gap) {
  if (read.character_boxes.size() != read.text.size() || line_height <= 0) return read;
  LineReading out = read;
  out.text.clear();
  out.character_confidence.clear();
  out.character_boxes.clear();
  const cv::Rect* previous = nullptr;
  for (std::size_t i = 0; i < read.text.size(); ++i) {
    const cv::Rect& box = read.character_boxes[i];
    if (read.text[i] == ' ') {
      previous = nullptr;
    } else if (!box.empty()) {
      if (previous && box.x - (previous->x + previous->width) >= min_gap * line_height) {
        out.text += ' ';
        out.character_confidence.push_back(1.0);
        out.character_boxes.emplace_back();
      }
      previous = &box;
    }
    out.text += read.text[i];
    out.character_confidence.push_back(i < read.character_confidence.size() ? read.character_confidence[i] : 1.0);
    out.character_boxes.push_back(box);
  }
  return out;
}

// how many characters the glyphs (the ink's connected parts) of a binary line hold: one a
// glyph, or as many as fit its width (touching characters join into one glyph), a character
// taken as `character_width` times the tallest glyph's height wide
long glyph_capacity(const cv::Mat& line, double character_width) {
  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(255 - line, labels, stats, centroids, 8);
  std::vector<cv::Size> glyphs;
  int tallest = 0;
  for (int i = 1; i < count; ++i) {
    if (stats.at<int>(i, cv::CC_STAT_AREA) < 4) continue;  // a speck, not a glyph
    glyphs.emplace_back(stats.at<int>(i, cv::CC_STAT_WIDTH), stats.at<int>(i, cv::CC_STAT_HEIGHT));
    tallest = std::max(tallest, glyphs.back().height);
  }
  long held = 0;
  for (const cv::Size& glyph : glyphs) held += std::max(1L, std::lround(glyph.width / (character_width * tallest)));
  return held;
}

// whether the engine read more characters on a line than its glyphs hold: it read one glyph
// twice (".O088" for ".O88")
bool more_characters_than_glyphs(long held, const std::string& text) {
  const auto characters = std::count_if(text.begin(), text.end(), [](char c) { return c != ' '; });
  return held > 0 && characters > held;
}

// the engine's least confidence in one of the line's characters (1 for a line of spaces)
double least_character_confidence(const LineReading& read) {
  double least = 1.0;
  for (std::size_t i = 0; i < read.character_confidence.size() && i < read.text.size(); ++i) {
    if (read.text[i] != ' ') least = std::min(least, read.character_confidence[i]);
  }
  return least;
}

// the part of a line reading from character `begin` to `end`
LineReading line_part(const LineReading& read, std::size_t begin, std::size_t end) {
  LineReading part;
  end = std::min(end, read.text.size());
  part.text = read.text.substr(begin, end - begin);
  part.confidence = read.confidence;
  for (std::size_t i = begin; i < end; ++i) {
    if (i < read.character_confidence.size()) part.character_confidence.push_back(read.character_confidence[i]);
    if (i < read.character_boxes.size()) part.character_boxes.push_back(read.character_boxes[i]);
  }
  return part;
}

// the usual OCR confusions, resolved by what the place in the line must hold
char as_digit(char c) {
  switch (c) {
    case 'O':
    case 'D':
    case 'Q':
    case 'o':
      return '0';
    case 'I':
    case 'l':
    case 'i':
    case '|':
    case 'J':
      return '1';
    case 'Z':
    case 'z':
      return '2';
    case 'A':
      return '4';
    case 'S':
    case 's':
      return '5';
    case 'G':
    case 'b':
      return '6';
    case 'T':
      return '7';
    case 'B':
      return '8';
    case 'g':
    case 'q':
      return '9';
    default:
      return c;
  }
}

char as_letter(char c) {
  switch (c) {
    case '0':
      return 'O';
    case '1':
      return 'I';
    case '2':
      return 'Z';
    case '4':
      return 'A';
    case '5':
      return 'S';
    case '6':
      return 'G';
    case '7':
      return 'T';
    case '8':
      return 'B';
    default:
      return c;
  }
}

bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_upper(char c) { return c >= 'A' && c <= 'Z'; }

// four digits of a year a label plausibly prints (the repair's range, lcc::RepairOptions)
bool plausible_year(const std::string& four) {
  if (four.size() != 4 || !std::all_of(four.begin(), four.end(), is_digit)) return false;
  const int year = std::stoi(four);
  return year >= 1450 && year <= 2100;
}

std::string lowercase(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

// the words of a line, split at spaces
std::vector<std::string> words_of(const std::string& text) {
  std::vector<std::string> words;
  std::istringstream in(text);
  for (std::string word; in >> word;) words.push_back(word);
  return words;
}

// the first word of a line; empty when it has none
std::string first_word_of(const std::string& text) {
  const std::vector<std::string> words = words_of(text);
  return words.empty() ? std::string() : words.front();
}

// an ordinal as LC prints it in the class part: "77th", "2d", "32D", "1st"
bool ordinal_word(const std::string& word) {
  std::size_t digits = 0;
  while (digits < word.size() && is_digit(word[digits])) ++digits;
  if (digits == 0 || digits > 3) return false;
  const std::string suffix = lowercase(word.substr(digits));
  return suffix == "st" || suffix == "nd" || suffix == "rd" || suffix == "th" || suffix == "d";
}

// a work number as musicians write it: a thematic catalogue's siglum and its number ("K.331",
// "B.64", "D.759", "S.814", "BWV1007"); docs/call_numbers.md
bool siglum_word(const std::string& word) {
  const bool bwv = word.rfind("BWV", 0) == 0 && word.size() > 3;
  const bool single = word.size() > 2 && std::string_view("KBDS").find(word[0]) != std::string_view::npos &&
                      word[1] == '.' && is_digit(as_digit(word[2]));
  return bwv || single;
}

// a caption read where a cutter was expected: a lowercase word, its period and a number
// ("op.59", "v.3", "no.12")
bool caption_line(const std::string& text) {
  const std::vector<std::string> words = words_of(text);
  if (words.empty()) return false;
  const std::string& word = words.front();
  if (siglum_word(word)) return true;
  std::size_t letters = 0;
  while (letters < word.size() && word[letters] >= 'a' && word[letters] <= 'z') ++letters;
  constexpr std::string_view kCaptions[] = {"op", "v", "vol", "no", "pt", "c", "bd", "nr", "suppl", "t"};
  const std::string_view caption = std::string_view(word).substr(0, letters);
  const bool listed = std::find(std::begin(kCaptions), std::end(kCaptions), caption) != std::end(kCaptions);
  return letters > 0 && listed && letters < word.size() && (word[letters] == '.' || is_digit(word[letters]));
}

// a cutter read as one ("C6", ".K5", ".G306 B2") or a year: the shapes a first reading stands by
bool cutter_or_year_line(const std::string& text) {
  for (const std::string& word : words_of(text)) {
    const std::size_t start = word.front() == '.' ? 1 : 0;
    const bool cutter = word.size() > start + 1 && is_upper(word[start]) &&
                        std::all_of(word.begin() + static_cast<std::ptrdiff_t>(start) + 1, word.end(), is_digit);
    const bool year = word.size() == 4 && std::all_of(word.begin(), word.end(), is_digit);
    if (!cutter && !year) return false;
  }
  return true;
}

// a cutter: a letter, then digits ("G306"); the letter is where the engine most often reads
// a digit (G/6, O/0, I/1), the digits where it reads letters
std::string normalise_cutter(const std::string& token) {
  std::string out;
  for (std::size_t i = 0; i < token.size(); ++i) {
    const char c = token[i];
    if (c == '.') {
      out += c;
      continue;
    }
    const bool first = out.empty() || out.back() == '.';
    out += first ? as_letter(c) : as_digit(c);
  }
  return out;
}

// the first four characters could be a year: digits, or letters engines read for digits
bool looks_like_year(const std::string& text) {
  if (text.size() < 4) return false;
  int digits = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    if (is_digit(text[i])) {
      ++digits;
    } else if (as_digit(text[i]) == text[i]) {
      return false;
    }
  }
  return digits >= 2;
}

std::string normalise_year(const std::string& text) {
  // the year's four digits first; then the extras ("v.1"), lowercase words and numbers
  std::string out;
  int digits = 0;
  for (char c : text) {
    if (digits < 4 && c != ' ' && c != '.') {
      out += as_digit(c);
      ++digits;
      continue;
    }
    out += c;
  }
  // engines drop the narrow space before an extra: "1981v.1"
  if (out.size() > 4 && is_digit(out[3]) && out[4] >= 'a' && out[4] <= 'z')
    out = out.substr(0, 4) + " " + out.substr(4);
  return out;
}

// a date between a map's cutters ("C6 1922 S3"): four digits of a plausible year after a
// cutter; a cutter whose letter was read as a digit ("6306" for G306) rarely is one
bool map_date(const std::string& word) { return plausible_year(word); }

std::string normalise_cutters(const std::string& text, bool first_of_label) {
  // split glued cutters ("R326W28"), then fix each one's letter and digits
  std::string spaced;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (i > 0 && is_upper(text[i]) && is_digit(text[i - 1])) spaced += ' ';
    spaced += text[i];
  }
  std::string out;
  std::size_t start = 0;
  while (start < spaced.size()) {
    std::size_t end = spaced.find(' ', start);
    if (end == std::string::npos) end = spaced.size();
    if (end > start) {
      const std::string word = spaced.substr(start, end - start);
      if (!out.empty()) out.push_back(' ');
      out.append(!out.empty() && map_date(word) ? word : normalise_cutter(word));
    }
    start = end + 1;
  }
  // the first cutter of the label starts with its period
  if (first_of_label && !out.empty() && out.front() != '.') out = "." + out;
  return out;
}

// a caption's number with a date glued to it, the narrow space not read ("K.1271995",
// "op.591990"): a number of five digits or more after a caption's period whose last four are
// a plausible year is split before them (no work or volume number runs that long)
std::string with_date_apart(const std::string& text) {
  std::string out = text;
  for (std::size_t start = out.find('.'); start != std::string::npos; start = out.find('.', start + 1)) {
    std::size_t end = start + 1;
    while (end < out.size() && is_digit(out[end])) ++end;
    if (end - start - 1 < 5 || (end < out.size() && out[end] != ' ')) continue;
    if (plausible_year(out.substr(end - 4, 4))) out.insert(out.begin() + static_cast<std::ptrdiff_t>(end - 4), ' ');
  }
  return out;
}

// an extra: a lowercase word, its period and a number ("v.1"); engines read the period as
// a letter and the digits as letters
std::string normalise_extra(const std::string& text) {
  std::size_t word = 0;
  while (word < text.size() && text[word] >= 'a' && text[word] <= 'z' &&
         !(word > 0 && is_digit(as_digit(text[word])) && text[word] != 'e'))
    ++word;
  if (word == 1 && text.size() >= 3 && text[1] != '.') {
    // one letter, then the period misread: "vel", "v,1"
    std::string out = text.substr(0, 1) + ".";
    for (char c : text.substr(2)) out += as_digit(c);
    return out;
  }
  std::string out = text.substr(0, word);
  for (char c : text.substr(word)) out += c == '.' || c == ' ' ? c : as_digit(c);
  return with_date_apart(out);
}

std::string trimmed(std::string text) {
  while (!text.empty() && text.front() == ' ') text.erase(text.begin());
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

// a line after `index` that holds a cutter (on a stacked label): its period, or, the period
// lost, a capital and a digit ("X56") on a line that could not be a year ("I987")
bool later_cutter(const std::vector<std::string>& read, std::size_t index) {
  for (std::size_t i = index + 1; i < read.size(); ++i) {
    const std::string text = trimmed(read[i]);
    if (text.empty()) continue;
    if (text.front() == '.') return true;
    if (is_upper(text.front()) && text.size() > 1 && is_digit(text[1]) && !looks_like_year(text)) return true;
  }
  return false;
}

// the third line is a period and characters that are digits or read for digits (".B4"), or
// digits alone ("7", the period lost): on a stacked label that is the class decimal (".84")
// or the first cutter (".B4", its letter read as a digit), and the image alone does not tell
// them apart
bool maybe_stacked_decimal(const std::vector<std::string>& read) {
  if (read.size() < 4) return false;
  const std::string text = trimmed(read[2]);
  if (!text.empty() && std::all_of(text.begin(), text.end(), is_digit)) return true;
  if (text.size() < 2 || text.front() != '.') return false;
  return std::all_of(text.begin() + 1, text.end(), [](char c) { return is_digit(as_digit(c)); });
}

// the class number's digits; a word after a space that is an ordinal or a date stays apart
// ("570.3 77th", "3717 1929"), else spaces are the engine's and go
std::string normalise_class_number(const std::string& text) {
  std::vector<std::string> words = words_of(text);
  std::string date;
  if (words.size() > 1) {
    const std::string& last = words.back();
    if (ordinal_word(last))
      date = lowercase(last);
    else if (last.size() == 4 && looks_like_year(last))
      date = normalise_year(last);
    if (!date.empty()) words.pop_back();
  }
  std::string line;
  for (const std::string& word : words) {
    for (char c : word) line += c == '.' ? c : as_digit(c);
  }
  if (!date.empty()) line.append(" ").append(date);
  return line;
}

// a line of a stacked label, before any cutter, that is the class part's ordinal ("77th"),
// or its date: four digits of a plausible year with a cutter after them ("1929")
bool class_part_date(const std::vector<std::string>& read, std::size_t index, const std::string& text,
                     bool stacked_decimal) {
  if (index < 2 || text.empty()) return false;
  if (ordinal_word(text)) return true;
  return !stacked_decimal && plausible_year(text) && later_cutter(read, index);
}

// a work number's siglum kept, its digits as digits ("K.33l" is K.331)
std::string normalise_siglum(const std::string& text) {
  std::string out;
  bool number = false;
  for (char c : text) {
    number = number || c == '.' || is_digit(c) || c == ' ';
    out += number && c != '.' && c != ' ' ? as_digit(c) : c;
  }
  return with_date_apart(out);
}

// what the lines' places and forms say they are: class letters; the class number (and, on
// narrow labels, its decimal on the next line); cutters, each a letter and digits; the year
// (digits) and its extras (lowercase words and numbers)
// (`stacked_decimal`: the third line, a period and what may be digits, is the class decimal
// whatever follows it)
std::vector<std::string> normalise_lines(const std::vector<std::string>& read, bool stacked_decimal = false) {
  std::vector<std::string> out;
  bool cutter_seen = false;
  for (std::size_t index = 0; index < read.size(); ++index) {
    const std::string text = trimmed(read[index]);
    std::string line;
    if (index == 0) {
      for (char c : text) {
        if (c != ' ') line += as_letter(c);
      }
    } else if (index == 1) {
      line = normalise_class_number(text);
    } else if (!cutter_seen && !out.empty() && class_part_date(read, index, text, stacked_decimal)) {
      // an ordinal or a date of the class part stacked under the class number
      out.back().push_back(' ');
      out.back().append(lowercase(text));
      continue;
    } else if (index == 2 && text.size() >= 2 && text.front() == '.' && !out.empty() &&
               (stacked_decimal || (is_digit(text[1]) && later_cutter(read, index)))) {
      // the class decimal stacked under the class number
      std::string decimal = ".";
      for (char c : text.substr(1)) decimal += as_digit(c);
      out.back() += decimal;
      continue;
    } else if (index == 2 && !text.empty() && std::all_of(text.begin(), text.end(), is_digit) && !out.empty() &&
               (stacked_decimal || later_cutter(read, index))) {
      // digits alone, a cutter after them: the class decimal, its period not read (a cutter
      // would have lost its period and had its letter read as a digit too)
      out.back() += "." + text;
      continue;
    } else if (!text.empty() && text.front() >= 'a' && text.front() <= 'z') {
      line = normalise_extra(text);
    } else if (cutter_seen && siglum_word(first_word_of(text))) {
      line = normalise_siglum(text);
    } else if (cutter_seen && looks_like_year(text)) {
      line = normalise_year(text);
    } else {
      line = normalise_cutters(text, !cutter_seen);
      cutter_seen = cutter_seen || !line.empty();
    }
    out.push_back(line);
  }
  return out;
}

// specks enclosed by a character's hole: the dot of a dotted zero, which engines read as 6
// or 8, and noise in the counters of other characters
void remove_enclosed_specks(cv::Mat& binary) {
  cv::Mat ink = 255 - binary;
  std::vector<std::vector<cv::Point>> contours;
  std::vector<cv::Vec4i> hierarchy;
  cv::findContours(ink, contours, hierarchy, cv::RETR_TREE, cv::CHAIN_APPROX_SIMPLE);
  for (std::size_t i = 0; i < contours.size(); ++i) {
    // a dark outer boundary (even depth) inside a hole (odd depth): depth two or more
    int depth = 0;
    for (int parent = hierarchy[i][3]; parent >= 0; parent = hierarchy[static_cast<std::size_t>(parent)][3]) ++depth;
    // only specks: a dark frame around the text would put every character at this depth
    const double speck = 6e-4 * binary.rows * binary.cols;
    if (depth >= 2 && depth % 2 == 0 && cv::contourArea(contours[i]) < speck) {
      cv::drawContours(binary, contours, static_cast<int>(i), cv::Scalar(255), cv::FILLED);
    }
  }
}

// ink joined to the label's edge: a spine's edge or a shadow the quad took in, which darkens
// every row and so joins the lines into one band
void clear_edge_ink(cv::Mat& binary) {
  const auto clear = [&](int x, int y) {
    if (binary.at<std::uint8_t>(y, x) == 0) cv::floodFill(binary, cv::Point(x, y), cv::Scalar(255));
  };
  for (int x = 0; x < binary.cols; ++x) {
    clear(x, 0);
    clear(x, binary.rows - 1);
  }
  for (int y = 0; y < binary.rows; ++y) {
    clear(0, y);
    clear(binary.cols - 1, y);
  }
}

// whether the ink of the text band `rows` runs to a side of `binary`
bool runs_to_side(const cv::Mat& binary, std::pair<int, int> rows) {
  const cv::Mat band = binary.rowRange(rows.first, rows.second);
  return cv::countNonZero(band.col(0)) < band.rows || cv::countNonZero(band.col(band.cols - 1)) < band.rows;
}

// the label's quad widened by `share` of its width on each side, along AB and DC
LabelQuad widened(const LabelQuad& label, double share) {
  LabelQuad out = label;
  const cv::Point2f top = static_cast<float>(share) * (label.corners[1] - label.corners[0]);
  const cv::Point2f bottom = static_cast<float>(share) * (label.corners[2] - label.corners[3]);
  out.corners[0] -= top;
  out.corners[1] += top;
  out.corners[2] += bottom;
  out.corners[3] -= bottom;
  return out;
}

}  // namespace

double label_angle(const LabelQuad& label) {
  const cv::Point2f& a = label.corners[0];
  const cv::Point2f& b = label.corners[1];
  return std::atan2(a.y - b.y, b.x - a.x);
}

cv::Mat upright_label(const cv::Mat& grey, const LabelQuad& label, double height) {
  const double width_px = label_width(label), height_px = label_height(label);
  if (width_px < 2.0 || height_px < 2.0) return {};
  const double scale = height / height_px;
  const cv::Point2f centre = label_centre(label);
  // rotate by -alpha about the centre (OpenCV's positive angle turns counter-clockwise on screen)
  const double alpha_degrees = units::degrees(label_angle(label));
  cv::Mat transform = cv::getRotationMatrix2D(centre, -alpha_degrees, scale);
  const cv::Size size(static_cast<int>(std::lround(width_px * scale)), static_cast<int>(std::lround(height)));
  if (size.width < 2 || size.height < 2) return {};
  transform.at<double>(0, 2) += size.width / 2.0 - centre.x;
  transform.at<double>(1, 2) += size.height / 2.0 - centre.y;
  cv::Mat upright;
  cv::warpAffine(grey, upright, transform, size, cv::INTER_CUBIC, cv::BORDER_REPLICATE);
  return upright;
}

namespace {

// the line at band `rows` of the label's inner part, which starts `top_offset` rows down the
// upright label, taken from the label widened by `share` of its width each side (upright at
// `height`, binarised at `threshold`), less the ink that reaches the band's edges: the label's
// side, the shelf behind it
cv::Mat widened_line(const cv::Mat& grey, const LabelQuad& label, double height, double threshold, int top_offset,
                     std::pair<int, int> rows, double share, int padding) {
  const cv::Mat wide = upright_label(grey, widened(label, share), height);
  if (wide.empty()) return {};
  // the band's rows in the widened upright, padded as line_image pads them
  const std::pair<int, int> shifted(top_offset + rows.first, top_offset + rows.second);
  const auto [top, bottom] = padded_rows(shifted, wide.rows);
  if (top >= bottom) return {};
  cv::Mat band;
  cv::threshold(wide.rowRange(top, bottom), band, threshold, 255, cv::THRESH_BINARY);
  remove_enclosed_specks(band);
  clear_edge_ink(band);
  return line_image(band, {shifted.first - top, shifted.second - top}, padding);
}

}  // namespace

std::vector<std::pair<int, int>> find_text_lines(const cv::Mat& binary, double min_line_fraction) {
  std::vector<std::pair<int, int>> bands;
  int start = -1;
  for (int r = 0; r <= binary.rows; ++r) {
    const bool text = r < binary.rows && binary.cols - cv::countNonZero(binary.row(r)) > 0;
    if (text && start < 0) start = r;
    if (!text && start >= 0) {
      bands.emplace_back(start, r);
      start = -1;
    }
  }
  int tallest = 0;
  for (const auto& band : bands) tallest = std::max(tallest, band.second - band.first);
  std::erase_if(bands, [&](const auto& band) { return band.second - band.first < min_line_fraction * tallest; });
  return bands;
}

std::string allowed_characters(int index, int count) {
  if (index == 0) return kLetters;
  if (index == 1) return kClassNumber;
  if (count >= 4 && index == count - 1) return kLastLine;  // year and extras, or a last cutter
  return kCutters;
}

LabelReader::LabelReader(OcrEngine& engine, ReaderParameters parameters) : engine_(engine), parameters_(parameters) {
  if (!(parameters_.character_width > 0.0) || !(parameters_.min_word_gap > 0.0) ||
      !(parameters_.widened_line_share >= 0.0) || !(parameters_.min_retry_text_height >= 0.0)) {
    throw InputError(
        "label reader: character_width and min_word_gap must be positive, widened_line_share and min_retry_text_height "
        "not "
        "negative");
  }
}

namespace {

// a reading nearer to a catalog entry is the better one; between equals, the surer
bool better_reading(const LabelReading& reading, const std::optional<lcc::CatalogMatch>& match,
                    const LabelReading& best, const std::optional<lcc::CatalogMatch>& best_match) {
  if (best.lines.empty()) return true;
  if (match.has_value() != best_match.has_value()) return match.has_value();
  if (match && match->cost != best_match->cost) return match->cost < best_match->cost;
  return reading.confidence > best.confidence;
}

// without a catalog, the call number that comes back most, at other thresholds and heights,
// by the confidence summed over its readings (the engine's confidence alone does not tell a
// wrong reading from a right one); its surest reading. Ties keep `best`'s
LabelReading most_agreed(std::vector<LabelReading> readings, LabelReading best) {
  std::map<std::string, double> agreement;
  for (const LabelReading& reading : readings) {
    if (reading.call_number) agreement[*reading.call_number] += reading.confidence;
  }
  std::optional<std::string> winner = best.call_number;
  double top = winner && agreement.count(*winner) ? agreement[*winner] : -1.0;
  for (const auto& [number, sum] : agreement) {
    if (sum > top + 1e-9) {
      top = sum;
      winner = number;
    }
  }
  if (!winner || winner == best.call_number) return best;
  std::optional<LabelReading> surest;
  for (LabelReading& reading : readings) {
    if (reading.call_number == winner && (!surest || reading.confidence > surest->confidence))
      surest = std::move(reading);
  }
  return std::move(*surest);
}

}  // namespace

std::optional<lcc::CatalogMatch> LabelReader::match_catalog(const LabelReading& reading) const {
  if (!catalog_ || reading.raw.empty()) return std::nullopt;
  std::optional<lcc::CatalogMatch> match = catalog_->match(reading.as_read());
  // a third line that may be the class decimal or the first cutter: the catalog, which
  // holds what the label can say, takes the reading nearer to one of its entries
  if (reading.stacked_decimal && *reading.stacked_decimal != reading.as_read()) {
    const std::optional<lcc::CatalogMatch> decimal = catalog_->match(*reading.stacked_decimal);
    if (decimal && (!match || decimal->cost < match->cost)) match = decimal;
  }
  return match;
}

LabelReading LabelReader::read(const cv::Mat& image, const LabelQuad& label) const {
  const cv::Mat grey = to_grey(image);
  std::vector<double> factors = {parameters_.threshold_factor};
  factors.insert(factors.end(), parameters_.retry_threshold_factors.begin(), parameters_.retry_threshold_factors.end());
  LabelReading best;
  std::optional<lcc::CatalogMatch> match;
  std::vector<LabelReading> readings;
  std::vector<std::optional<std::string>> numbers_read;  // each reading's call number
  bool accepted = false;
  bool agreed = false;
  bool too_small = false;
  for (double factor : factors) {
    for (double height : parameters_.label_heights) {
      LabelReading reading = read_at(grey, label, height, factor);
      numbers_read.push_back(reading.call_number);
      if (!catalog_) readings.push_back(reading);
      std::optional<lcc::CatalogMatch> reading_match = match_catalog(reading);
      if (better_reading(reading, reading_match, best, match)) {
        best = std::move(reading);
        match = std::move(reading_match);
      }
      // the retries stop at a sure reading (with a catalog, only an entry read exactly), or
      // at an entry the catalog takes with a clear lead over the next (catalog_stop_lead)
      const bool sure =
          best.confidence >= parameters_.accept_confidence && (!catalog_ || (match && match->cost == 0.0));
      accepted = sure || (match && match->runner_up_cost - match->cost >= parameters_.catalog_stop_lead);
      if (accepted) break;
      // text too small for any height or threshold: without a catalog to land a garbled
      // reading on its entry, a closer view reads it, not a retry (decided on the first)
      if (!catalog_ && readings.size() == 1 && readings.front().text_height > 0.0 &&
          readings.front().text_height < parameters_.min_retry_text_height) {
        too_small = true;
        break;
      }
      if (!catalog_ && parameters_.agreeing_readings > 0 && readings.back().call_number &&
          std::count_if(readings.begin(), readings.end(), [&](const LabelReading& r) {
            return r.call_number == readings.back().call_number;
          }) >= parameters_.agreeing_readings) {
        agreed = true;
        break;
      }
    }
    if (accepted || agreed || too_small) break;
  }
  // a sure reading that stopped the retries stands, as a sure first one does; when none was
  // sure (or readings that agree stopped them), without a catalog, the readings' agreement
  // chooses
  if (!accepted && readings.size() > 1) best = most_agreed(std::move(readings), std::move(best));
  best.readings_taken = static_cast<int>(numbers_read.size());
  best.readings_agreeing =
      best.call_number ? static_cast<int>(std::count(numbers_read.begin(), numbers_read.end(), best.call_number)) : 0;
  if (match) {
    // the catalog holds what the label can say: a clear match is believed, and its
    // confidence falls with the edits it took and rises with its lead over the next entry
    best.catalog_entry = match->call_number;
    best.catalog_cost = match->cost;
    const double lead = std::min(match->runner_up_cost - match->cost, 4.0);
    best.confidence = std::max(best.confidence * (match->cost == 0.0 ? 1.0 : 0.0),
                               std::exp2(-match->cost) * (1.0 - std::exp2(-lead)));
  }
  const ConfidenceModel& model = catalog_ ? with_catalog_confidence_model() : as_read_confidence_model();
  best.probability = best.call_number || best.catalog_entry ? model.probability(evidence_of(best)) : 0.0;
  return best;
}

LineReading LabelReader::read_line(const cv::Mat& line, int index, int count) const {
  LineReading first = engine_.read_line(line, allowed_characters(index, count));
  const std::string text = trimmed(first.text);
  if (text.empty()) return first;
  const bool all_digits = std::all_of(text.begin(), text.end(), is_digit);
  // a second word beside the class number, or digits alone under it: perhaps an ordinal
  if ((index == 1 && words_of(text).size() > 1) || (index == 2 && all_digits && text.size() <= 3)) {
    LineReading again = engine_.read_line(line, kOrdinal);
    const std::vector<std::string> words = words_of(again.text);
    if (!words.empty() && ordinal_word(words.back())) return again;
    return first;
  }
  // a word and a number after its period where cutters stand ("0.59", "0P.59"): a cutter's
  // period comes first, so perhaps a caption, which has lowercase letters
  const std::string first_word = first_word_of(text);
  const std::size_t period = first_word.find('.');
  if (index >= 2 && index < count - 1 && period != std::string::npos && period > 0 && !cutter_or_year_line(text)) {
    LineReading again = engine_.read_line(line, kLastLine);
    if (caption_line(trimmed(again.text))) return again;
  }
  return first;
}

namespace {

// the call number the read lines say: as read where it parses, else the grammar's best
// repair (at most `repair_max_cost`), its confidence the engine's lowered by the repair
void parse_lines(LabelReading& reading, double repair_max_cost) {
  if (maybe_stacked_decimal(reading.lines)) {
    const std::vector<std::string> decimal = normalise_lines(reading.lines, true);
    std::string joined;
    for (const std::string& line : decimal) {
      if (!line.empty()) joined += (joined.empty() ? "" : " ") + line;
    }
    const lcc::ParseResult parsed = lcc::parse(joined);
    reading.stacked_decimal = parsed.ok() ? parsed.value->canonical() : joined;
  }
  reading.lines = normalise_lines(reading.lines);
  for (const std::string& line : reading.lines) {
    if (line.empty()) continue;
    reading.raw += (reading.raw.empty() ? "" : " ") + line;
  }
  if (reading.raw.empty()) return;
  // a reading that parses in the common form stands as read; the grammar repair is for
  // those that do not, and for the rarer forms, which it weighs against the common ones
  // near them (lcc::RepairOptions::rare_form_cost)
  const lcc::ParseResult parsed = lcc::parse(reading.raw, lcc::Grammar::strict);
  if (parsed.ok()) {
    reading.call_number = parsed.value->canonical();
    reading.confidence = reading.engine_confidence;
    return;
  }
  // the best repair, and the next to tell a tie
  lcc::RepairOptions repair;
  repair.max_candidates = 2;
  repair.max_cost = repair_max_cost;
  const std::vector<lcc::RepairCandidate> candidates = lcc::repair_ocr(reading.raw, {}, repair);
  if (candidates.empty()) {
    reading.confidence = 0.0;
    return;
  }
  reading.call_number = candidates.front().number.canonical();
  reading.repairs = candidates.front().changes;
  reading.repair_cost = candidates.front().cost;
  // a repair is a guess: each unit of its cost halves the confidence, and a tie with a
  // second candidate leaves no reason to prefer the first
  const bool tie = candidates.size() > 1 && candidates[1].cost - candidates[0].cost < 1e-9;
  reading.confidence = tie ? 0.0 : reading.engine_confidence * std::exp2(-candidates.front().cost);
}

}  // namespace

std::vector<LineReading> LabelReader::read_first_line(const cv::Mat& line, long glyph_capacity, int count) const {
  constexpr long kMaxClassLetters = 3;  // LC classes are one to three letters
  if (glyph_capacity <= kMaxClassLetters) return {read_line(line, 0, count)};
  const LineReading read = engine_.read_line(line, kCutters);
  // the letters run to the first digit after one letter at least; the number from there
  std::size_t start = 0;
  while (start < read.text.size() && read.text[start] == ' ') ++start;
  std::size_t split = start + 1;
  while (split < read.text.size() && !is_digit(read.text[split])) ++split;
  if (split >= read.text.size()) return {read};
  return {line_part(read, start, split), line_part(read, split, read.text.size())};
}

LabelReading LabelReader::read_at(const cv::Mat& grey, const LabelQuad& label, double height,
                                  double threshold_factor) const {
  LabelReading reading;
  const cv::Mat upright = upright_label(grey, label, height);
  if (upright.empty()) return reading;
  const int mx = static_cast<int>(upright.cols * parameters_.margin),
            my = static_cast<int>(upright.rows * parameters_.margin);
  if (upright.cols - 2 * mx < 4 || upright.rows - 2 * my < 4) return reading;
  const cv::Mat inner = upright(cv::Rect(mx, my, upright.cols - 2 * mx, upright.rows - 2 * my));
  // the local binarisation: Otsu's threshold on this label alone
  cv::Mat binary;
  const double otsu = cv::threshold(inner, binary, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  const double threshold = otsu * threshold_factor;
  if (threshold_factor != 1.0) cv::threshold(inner, binary, threshold, 255, cv::THRESH_BINARY);
  remove_enclosed_specks(binary);

  std::vector<std::pair<int, int>> bands = find_text_lines(binary, parameters_.min_line_fraction);
  if (bands.size() < 2) {
    // no two lines: perhaps what the quad took in beyond the paper joins them
    clear_edge_ink(binary);
    bands = find_text_lines(binary, parameters_.min_line_fraction);
  }
  // the lines' median height, in the image's pixels: what says whether a closer view would help
  if (!bands.empty()) {
    std::vector<int> heights;
    for (const auto& band : bands) heights.push_back(band.second - band.first);
    std::nth_element(heights.begin(), heights.begin() + heights.size() / 2, heights.end());
    reading.text_height = heights[heights.size() / 2] * label_height(label) / height;
  }
  const int count = static_cast<int>(bands.size());
  if (count < 2) return reading;
  double worst = 1.0, least_character = 1.0;
  int shift = 0;  // 1 once the class number was read on the first line, beside its letters
  for (int i = 0; i < count; ++i) {
    // a label printer fits the text to the label's width: where a line's ink runs to the
    // side of the inner part, the margin or the quad cut into its characters
    const cv::Mat line = runs_to_side(binary, bands[i])
                             ? widened_line(grey, label, height, threshold, my, bands[i],
                                            parameters_.widened_line_share, parameters_.line_padding)
                             : line_image(binary, bands[i], parameters_.line_padding);
    const long held = line.empty() ? 0 : glyph_capacity(line, parameters_.character_width);
    LineReading read;
    if (i == 0 && !line.empty()) {
      std::vector<LineReading> first = read_first_line(line, held, count);
      if (first.size() == 2) {
        shift = 1;
        const double believed = more_characters_than_glyphs(held, first[0].text + first[1].text)
                                    ? 0.5 * first[0].confidence
                                    : first[0].confidence;
        for (const LineReading& part : first) {
          reading.lines.push_back(part.text);
          least_character = std::min(least_character, least_character_confidence(part));
        }
        worst = std::min(worst, first[0].text.empty() || first[1].text.empty() ? 0.0 : believed);
        continue;
      }
      read = std::move(first.front());
    } else if (!line.empty()) {
      read = read_line(line, i + shift, count + shift);
    }
    const int index = i + shift, lines = count + shift;
    // below the class number, a word gap the engine read no space for parts two cutters
    if (index >= 2) read = with_word_spaces(read, bands[i].second - bands[i].first, parameters_.min_word_gap);
    reading.lines.push_back(line.empty() ? read.text : undo_shape_misreads(line, read, index, lines));
    const double believed =
        !line.empty() && more_characters_than_glyphs(held, read.text) ? 0.5 * read.confidence : read.confidence;
    worst = std::min(worst, read.text.empty() ? 0.0 : believed);
    least_character = std::min(least_character, read.text.empty() ? 0.0 : least_character_confidence(read));
  }
  reading.engine_confidence = worst;
  reading.least_character_confidence = least_character;
  parse_lines(reading, parameters_.repair_max_cost);
  return reading;
}

std::optional<double> closer_look_distance(const LabelReading& reading, double distance,
                                           const CloserLookParameters& parameters, int fineness) {
  if (!(distance > 0.0)) throw InputError("closer look: the distance must be positive");
  if (fineness < 1) throw InputError("closer look: the fineness " + std::to_string(fineness) + " is below 1");
  if (!(parameters.min_text_height > 0.0) || !(parameters.wanted_text_height > 0.0) ||
      !(parameters.min_distance > 0.0) || !(parameters.back_off > 0.0) || !(parameters.tie_step > 0.0)) {
    throw InputError(
        "closer look: the text heights, the least distance, the back-off and the tie step must be positive");
  }
  const double text_height = reading.text_height / fineness;  // in the video frame's pixels
  const bool unread = !reading.call_number || text_height <= 0.0;
  if (!unread && text_height >= parameters.min_text_height) return std::nullopt;
  const double wanted = unread ? 0.0 : distance * text_height / parameters.wanted_text_height;
  const double closer = std::max(wanted, parameters.min_distance);
  if (closer >= distance) return std::nullopt;
  return closer;
}

ReaderParameters closer_view_reader_parameters(ReaderParameters parameters) {
  parameters.accept_confidence = std::numeric_limits<double>::infinity();
  parameters.agreeing_readings = 2;
  parameters.min_retry_text_height = 0.0;
  return parameters;
}

std::size_t median_reading(const std::vector<LabelReading>& readings, std::size_t preferred,
                           const std::vector<double>& weights) {
  if (readings.empty()) throw InputError("median reading: no readings");
  if (preferred >= readings.size()) throw InputError("median reading: the preferred reading is out of range");
  if (!weights.empty() && weights.size() != readings.size())
    throw InputError("median reading: one weight a reading, or none");
  for (double w : weights) {
    if (!(w >= 0.0) || !std::isfinite(w)) throw InputError("median reading: a weight is negative or not finite");
  }
  // each other reading's distance weighed by how much it counts; one that gave no call
  // number has nothing to vote for
  std::vector<double> spread(readings.size(), 0.0);
  for (std::size_t i = 0; i < readings.size(); ++i) {
    for (std::size_t j = 0; j < readings.size(); ++j) {
      const double weight = !readings[j].call_number ? 0.0 : weights.empty() ? 1.0 : weights[j];
      if (i != j && weight > 0.0)
        spread[i] += weight * lcc::ocr_edit_cost(readings[i].as_read(), readings[j].as_read(), 1.0);
    }
  }
  const double least = *std::min_element(spread.begin(), spread.end());
  if (spread[preferred] <= least) return preferred;
  return static_cast<std::size_t>(std::find(spread.begin(), spread.end(), least) - spread.begin());
}

}  // namespace librarian::vision
