#include "librarian/lcc/shelf_order.h"

#include <algorithm>
#include <cstddef>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "librarian/lcc/call_number.h"
#include "librarian/lcc/shelf_key.h"

namespace librarian::lcc {

std::vector<std::string> in_shelf_order(std::vector<std::string> call_numbers) {
  // each number parsed once: the shelf key's byte order is the shelf order
  std::vector<std::pair<std::string, std::string>> keyed;
  keyed.reserve(call_numbers.size());
  for (std::string& number : call_numbers) {
    std::string key = shelf_key(parse_or_throw(number));
    keyed.emplace_back(std::move(key), std::move(number));
  }
  std::sort(keyed.begin(), keyed.end());
  keyed.erase(std::unique(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) { return a.first == b.first; }),
              keyed.end());
  std::vector<std::string> ordered;
  ordered.reserve(keyed.size());
  for (auto& [key, number] : keyed) ordered.push_back(std::move(number));
  return ordered;
}

std::vector<std::optional<std::string>> entries_from_shelf_order(const std::vector<std::optional<std::string>>& matched,
                                                                 const std::vector<std::string>& catalog_in_order) {
  std::unordered_map<std::string, std::size_t> place;
  for (std::size_t i = 0; i < catalog_in_order.size(); ++i) place.emplace(catalog_in_order[i], i);
  std::vector<std::optional<std::string>> entries = matched;
  // a book matched elsewhere in the row is not in a run as well
  std::unordered_set<std::string> seen;
  for (const std::optional<std::string>& entry : matched) {
    if (entry) seen.insert(*entry);
  }
  std::optional<std::size_t> last_matched;
  for (std::size_t j = 0; j < matched.size(); ++j) {
    if (!matched[j]) continue;
    if (last_matched && j - *last_matched > 1) {
      const auto left = place.find(*matched[*last_matched]), right = place.find(*matched[j]);
      const std::size_t run = j - *last_matched - 1;
      const bool fits = left != place.end() && right != place.end() && right->second > left->second &&
                        right->second - left->second - 1 == run;
      bool taken = false;
      for (std::size_t k = 1; fits && k <= run; ++k)
        taken = taken || seen.count(catalog_in_order[left->second + k]) > 0;
      if (fits && !taken) {
        for (std::size_t k = 1; k <= run; ++k) entries[*last_matched + k] = catalog_in_order[left->second + k];
      }
    }
    last_matched = j;
  }
  return entries;
}

}  // namespace librarian::lcc
