#pragma once
/// @file
/// The library's catalog as the robot holds it: every catalogued book, on the shelves or
/// not, with what the library records of it (not its thickness or mass). The robot reads
/// labels against it and reasons with its shelf order; it is what a real library gives the
/// robot too.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "librarian/lcc/catalog_index.h"

namespace librarian::tasks {

/// What a library's catalog records of one book (a MARC record's call number, title,
/// author, date and, from its physical description, the height in centimetres). A catalog
/// records neither a book's thickness nor its weight: the grasp measures both itself.
struct CatalogRecord {
  std::string call_number;       ///< canonical
  std::string title;             ///< may be empty
  std::string author;            ///< may be empty
  std::optional<int> year;       ///< of publication, when recorded
  std::optional<int> height_cm;  ///< the book's height, rounded up to the centimetre, when recorded
};

/// An immutable catalog: the records, their call numbers ready for matching readings
/// (lcc::CatalogIndex) and in shelf order (lcc::in_shelf_order).
class Catalog {
 public:
  /// @throws InputError for a record whose call number is not canonical. A number listed
  /// twice is matched once and found as its first record.
  explicit Catalog(std::vector<CatalogRecord> records);
  /// A record a line, blank lines and '#' comments aside: the call number alone, or followed
  /// by tab-separated fields, each optional: the height (whole cm), the year, the title and
  /// the author (catalog_file_text writes them). A '#' in the call number's field starts a
  /// comment. @throws InputError naming the file and line of a line that is no call number or
  /// has a field out of range, or for a file that cannot be read or lists none.
  static Catalog load_file(const std::filesystem::path& file);

  const lcc::CatalogIndex& index() const { return index_; }
  /// Every call number, in the order the shelves hold them.
  const std::vector<std::string>& in_shelf_order() const { return in_shelf_order_; }
  /// The record of `call_number` (canonical), or nullptr when the library has none.
  const CatalogRecord* find(const std::string& call_number) const;
  std::size_t size() const { return records_.size(); }
  const std::vector<CatalogRecord>& records() const { return records_; }

 private:
  std::vector<CatalogRecord> records_;
  std::unordered_map<std::string, std::size_t> by_call_number_;
  std::vector<std::string> in_shelf_order_;
  lcc::CatalogIndex index_;
};

/// The catalog as load_file reads it back: a header comment, then one tab-separated record
/// a line (tabs and line breaks in titles and authors become spaces).
std::string catalog_file_text(const Catalog& catalog);

}  // namespace librarian::tasks
