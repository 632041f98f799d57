#include "librarian/tasks/catalog.h"

#include <fstream>

#include "librarian/common/error.h"
#include "librarian/lcc/call_number.h"
#include "librarian/lcc/shelf_order.h"

namespace librarian::tasks {
namespace {

std::vector<std::string> call_numbers_of(const std::vector<CatalogRecord>& records) {
  std::vector<std::string> numbers;
  numbers.reserve(records.size());
  for (const CatalogRecord& record : records) numbers.push_back(record.call_number);
  return numbers;
}

// the fields of a line split at tabs, the call number's with its comment cut off; empty
// for a blank or comment line
std::vector<std::string> catalog_fields(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  for (;;) {
    const std::size_t tab = line.find('\t', start);
    fields.push_back(line.substr(start, tab == std::string::npos ? std::string::npos : tab - start));
    if (tab == std::string::npos) break;
    start = tab + 1;
  }
  // a comment in the call number's field ends the line
  if (const std::size_t comment = fields[0].find('#'); comment != std::string::npos) {
    fields[0].erase(comment);
    fields.resize(1);
  }
  const auto trim = [](std::string& f) {
    const auto first = f.find_first_not_of(" \r"), last = f.find_last_not_of(" \r");
    f = first == std::string::npos ? std::string() : f.substr(first, last - first + 1);
  };
  for (std::string& f : fields) trim(f);
  if (fields[0].empty()) {
    for (const std::string& f : fields)
      if (!f.empty()) return {"", f};  // fields without a call number: an error for the caller
    return {};
  }
  return fields;
}

// a whole number field, empty for none
std::optional<int> number_field(const std::string& text, const char* what, const std::string& where) {
  if (text.empty()) return std::nullopt;
  std::size_t used = 0;
  int value = 0;
  try {
    value = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size()) throw InputError(where + ": the " + what + " '" + text + "' is not a whole number");
  return value;
}

// a line's record, or nullopt for a blank or comment line
std::optional<CatalogRecord> catalog_line(const std::string& line, const std::string& where) {
  const std::vector<std::string> fields = catalog_fields(line);
  if (fields.empty()) return std::nullopt;
  if (fields[0].empty()) throw InputError(where + ": fields without a call number first");
  if (fields.size() > 5) throw InputError(where + ": more than 5 tab-separated fields");
  const lcc::ParseResult parsed = lcc::parse(fields[0]);
  if (!parsed.ok()) throw InputError(where + ": '" + fields[0] + "' is not a call number: " + parsed.error.reason);
  CatalogRecord record{parsed.value->canonical(), {}, {}, std::nullopt, std::nullopt};
  const auto field = [&](std::size_t i) { return i < fields.size() ? fields[i] : std::string(); };
  record.height_cm = number_field(field(1), "height (cm)", where);
  if (record.height_cm && !(*record.height_cm > 0 && *record.height_cm < 1000))
    throw InputError(where + ": a height of " + field(1) + " cm, not in 1..999");
  record.year = number_field(field(2), "year", where);
  record.title = field(3);
  record.author = field(4);
  return record;
}

}  // namespace

Catalog::Catalog(std::vector<CatalogRecord> records)
    : records_(std::move(records)),
      in_shelf_order_(lcc::in_shelf_order(call_numbers_of(records_))),
      index_(call_numbers_of(records_)) {
  for (std::size_t i = 0; i < records_.size(); ++i) {
    const std::string& number = records_[i].call_number;
    const lcc::ParseResult parsed = lcc::parse(number);
    if (!parsed.ok() || parsed.value->canonical() != number) {
      throw InputError("catalog: '" + number + "' is not a canonical call number");
    }
    if (const std::optional<int>& h = records_[i].height_cm; h && !(*h > 0 && *h < 1000)) {
      throw InputError("catalog: '" + number + "' has a height of " + std::to_string(*h) + " cm, not in 1..999");
    }
    by_call_number_.emplace(number, i);  // a number listed twice is found as its first record
  }
}

Catalog Catalog::load_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot open the catalog file");
  std::vector<CatalogRecord> records;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (auto record = catalog_line(line, file.string() + ":" + std::to_string(number)))
      records.push_back(std::move(*record));
  }
  if (records.empty()) throw InputError(file.string() + ": the catalog file lists no call numbers");
  return Catalog(std::move(records));
}

std::string catalog_file_text(const Catalog& catalog) {
  std::string text = "# call number\theight (cm)\tyear\ttitle\tauthor\n";
  const auto clean = [](std::string f) {
    for (char& c : f)
      if (c == '\t' || c == '\n' || c == '\r') c = ' ';
    return f;
  };
  for (const CatalogRecord& r : catalog.records()) {
    text += r.call_number + "\t" + (r.height_cm ? std::to_string(*r.height_cm) : "") + "\t" +
            (r.year ? std::to_string(*r.year) : "") + "\t" + clean(r.title) + "\t" + clean(r.author) + "\n";
  }
  return text;
}

const CatalogRecord* Catalog::find(const std::string& call_number) const {
  const auto found = by_call_number_.find(call_number);
  return found == by_call_number_.end() ? nullptr : &records_[found->second];
}

}  // namespace librarian::tasks
