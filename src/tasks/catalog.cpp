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

// a line's call number, or nullopt for a blank or comment line
std::optional<std::string> catalog_line(std::string line, const std::string& where) {
  const std::size_t comment = line.find('#');
  if (comment != std::string::npos) line.erase(comment);
  const auto first = line.find_first_not_of(" \t\r"), last = line.find_last_not_of(" \t\r");
  if (first == std::string::npos) return std::nullopt;
  const std::string text = line.substr(first, last - first + 1);
  const lcc::ParseResult parsed = lcc::parse(text);
  if (!parsed.ok()) throw InputError(where + ": '" + text + "' is not a call number: " + parsed.error.reason);
  return parsed.value->canonical();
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
    if (auto call_number = catalog_line(line, file.string() + ":" + std::to_string(number))) {
      records.push_back({std::move(*call_number), {}, {}, std::nullopt, std::nullopt});
    }
  }
  if (records.empty()) throw InputError(file.string() + ": the catalog file lists no call numbers");
  return Catalog(std::move(records));
}

const CatalogRecord* Catalog::find(const std::string& call_number) const {
  const auto found = by_call_number_.find(call_number);
  return found == by_call_number_.end() ? nullptr : &records_[found->second];
}

}  // namespace librarian::tasks
