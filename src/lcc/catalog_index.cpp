#include "librarian/lcc/catalog_index.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "librarian/common/error.h"

namespace librarian::lcc {
namespace {

std::string without_spaces(std::string_view text) {
  std::string out;
  for (char c : text) {
    if (c != ' ') out += c;
  }
  return out;
}

// pairs OCR engines confuse on spine labels (dotted zeros read as 6, 8 or 9 among them)
bool confusable(char a, char b) {
  constexpr std::string_view kPairs[] = {"0O", "0D", "0Q", "1I", "1l", "1J", "2Z", "5S", "6G", "8B",
                                         "4A", "7T", "06", "08", "09", "38", "56", "69", ".,"};
  for (std::string_view pair : kPairs) {
    if ((a == pair[0] && b == pair[1]) || (a == pair[1] && b == pair[0])) return true;
  }
  return false;
}

}  // namespace

double ocr_edit_cost(std::string_view read_text, std::string_view truth_text, double confusion_cost) {
  const std::string a = without_spaces(read_text), b = without_spaces(truth_text);
  std::vector<double> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = static_cast<double>(j);
  for (std::size_t i = 1; i <= a.size(); ++i) {
    double diagonal = row[0];
    row[0] = static_cast<double>(i);
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const double above = row[j];
      const double substitution = a[i - 1] == b[j - 1] ? 0.0 : confusable(a[i - 1], b[j - 1]) ? confusion_cost : 1.0;
      row[j] = std::min({row[j] + 1.0, row[j - 1] + 1.0, diagonal + substitution});
      diagonal = above;
    }
  }
  return row[b.size()];
}

CatalogIndex::CatalogIndex(std::vector<std::string> call_numbers) {
  std::sort(call_numbers.begin(), call_numbers.end());
  call_numbers.erase(std::unique(call_numbers.begin(), call_numbers.end()), call_numbers.end());
  entries_.reserve(call_numbers.size());
  for (std::string& number : call_numbers) {
    std::string compact = without_spaces(number);
    entries_.push_back({std::move(number), std::move(compact)});
  }
}

std::optional<CatalogMatch> CatalogIndex::match(std::string_view read, const CatalogMatchOptions& options) const {
  const std::string compact = without_spaces(read);
  if (compact.empty()) return std::nullopt;
  const double infinity = std::numeric_limits<double>::infinity();
  double best = infinity, second = infinity;
  const Entry* found = nullptr;
  for (const Entry& entry : entries_) {
    // the length alone bounds the cost from below
    const double length_gap = std::abs(static_cast<double>(entry.compact.size()) - static_cast<double>(compact.size()));
    if (length_gap > options.max_cost + options.margin || length_gap >= second) continue;
    const double cost = ocr_edit_cost(compact, entry.compact, options.confusion_cost);
    if (cost < best) {
      second = best;
      best = cost;
      found = &entry;
    } else if (cost < second) {
      second = cost;
    }
  }
  // an exact reading stands even beside a confusable neighbour: matching it changes nothing
  if (!found || best > options.max_cost || (best > 0.0 && second - best < options.margin)) return std::nullopt;
  return CatalogMatch{found->call_number, best, second};
}

std::optional<std::size_t> nearest_to_sought(const std::vector<std::string>& readings,
                                             const std::vector<bool>& other_book, std::string_view sought,
                                             const SoughtMatchOptions& options) {
  if (readings.size() != other_book.size()) {
    throw InputError("nearest_to_sought: " + std::to_string(readings.size()) + " readings but " +
                     std::to_string(other_book.size()) + " other-book marks");
  }
  std::optional<std::size_t> nearest;
  double best = std::numeric_limits<double>::infinity(), second = best;
  for (std::size_t i = 0; i < readings.size(); ++i) {
    const double cost = ocr_edit_cost(readings[i], sought, options.confusion_cost);
    if (cost < best) {
      second = best;
      best = cost;
      nearest = i;
    } else {
      second = std::min(second, cost);
    }
  }
  const double length = static_cast<double>(without_spaces(sought).size());
  if (!nearest || other_book[*nearest] || best > options.max_share * length || second - best < options.margin) {
    return std::nullopt;
  }
  return nearest;
}

}  // namespace librarian::lcc
