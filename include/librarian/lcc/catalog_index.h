#pragma once
/// @file
/// Matching an OCR reading against the library's catalog: the call number the label most
/// likely carries, among those the library holds. The catalog is what the real robot knows
/// too (the library database), so reading against it is fair; a book missing from it is
/// left as read.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace librarian::lcc {

struct CatalogMatchOptions {
  /// Largest edit cost accepted (a wrong or missing character costs 1, a common OCR
  /// confusion such as 0/O, 1/I, 0/6 or G/6 costs `confusion_cost`).
  double max_cost = 3.0;
  double confusion_cost = 0.5;
  /// The best match must be cheaper than the second by at least this much.
  double margin = 1.0;
};

struct CatalogMatch {
  std::string call_number;  ///< canonical, as the catalog holds it
  double cost = 0.0;
  double runner_up_cost = 0.0;  ///< the second-best entry's cost (infinity when none)
};

/// The call numbers of a catalog, ready for matching. Immutable once built.
class CatalogIndex {
 public:
  /// @param call_numbers canonical call numbers; duplicates are kept once
  explicit CatalogIndex(std::vector<std::string> call_numbers);

  /// The entry nearest to `read` (spaces ignored), when it is near enough and clearly
  /// nearer than any other (an exact match needs no margin).
  std::optional<CatalogMatch> match(std::string_view read, const CatalogMatchOptions& options = {}) const;

  std::size_t size() const { return entries_.size(); }

 private:
  struct Entry {
    std::string call_number;
    std::string compact;  ///< without spaces
  };
  std::vector<Entry> entries_;
};

/// The weighted edit distance used by CatalogIndex (spaces ignored).
double ocr_edit_cost(std::string_view read, std::string_view truth, double confusion_cost);

/// How near a reading must be to the call number sought to be taken for it.
struct SoughtMatchOptions {
  /// Largest edit cost, as a share of the sought number's characters (spaces ignored).
  double max_share = 0.4;
  /// The nearest reading must be cheaper than every other by at least this much.
  double margin = 3.0;
  double confusion_cost = 0.5;
};

/// The reading that is most likely the label of the book sought, when no reading is exactly
/// it: the nearest to `sought` (by ocr_edit_cost), when near enough and clearly nearer than
/// every other. `other_book[i]` marks a reading known to be another book's label (it matched
/// another catalog entry); when that one is the nearest there is no answer.
/// @throws InputError when the two lists differ in length.
std::optional<std::size_t> nearest_to_sought(const std::vector<std::string>& readings,
                                             const std::vector<bool>& other_book, std::string_view sought,
                                             const SoughtMatchOptions& options = {});

}  // namespace librarian::lcc
