#include "librarian/lcc/shelf_key.h"

#include <cstdio>

namespace librarian::lcc {
namespace {

std::string padded(long value, int width) {
  char text[32];
  std::snprintf(text, sizeof text, "%0*ld", width, value);
  return text;
}

std::string without_trailing_zeros(std::string digits) {
  while (!digits.empty() && digits.back() == '0') digits.pop_back();
  return digits;
}

// a year or class date: the number padded to four digits, then its letters
std::string date_field(const std::string& date) {
  if (date.empty()) return "";
  std::size_t i = 0;
  while (i < date.size() && date[i] >= '0' && date[i] <= '9') ++i;
  return padded(std::stol(date.substr(0, i)), 4) + date.substr(i);
}

}  // namespace

std::string shelf_key(const CallNumber& number) {
  // every field ends in a space: it sorts below digits and letters, so a missing field (just
  // its space) comes before any present one
  std::string key;
  const auto field = [&key](const std::string& value) {
    key.append(value);
    key.push_back(' ');
  };
  field(number.class_letters);
  field(padded(number.class_integer, 4));
  field(without_trailing_zeros(number.class_decimal));
  field(date_field(number.class_date));
  // cutters and dates as one sequence, a field each: a date starts with a digit, which sorts
  // below a cutter's letter; the empty field that closes the sequence sorts below both
  for (const Cutter& cutter : number.cutters) {
    field(cutter.letter + without_trailing_zeros(cutter.digits));
    if (!cutter.date.empty()) field(date_field(cutter.date));
  }
  if (!number.year.empty()) field(date_field(number.year));
  field("");
  for (const ExtraPart& part : number.extras) {
    field(part.word);
    // a range's end after a hyphen, which sorts above the field's closing space
    std::string count = part.number ? padded(*part.number, 9) : "";
    if (part.through) count.append("-").append(padded(*part.through, 9));
    field(count);
    // a date starts with a digit: below the next caption's word, above the key's end
    if (!part.date.empty()) field(date_field(part.date));
  }
  return key;
}

}  // namespace librarian::lcc
