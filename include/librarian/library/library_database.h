#pragma once
/// @file
/// The library's persistent memory in SQLite: the catalog, and the representation of paper
/// 001 section 3.1 (the first call number of each bookcase, entered by hand, then updated
/// from what the robot observes, with the codes seen on each shelf and when).

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "librarian/lcc/call_number.h"
#include "librarian/library/library_description.h"

struct sqlite3;

namespace librarian::library {

/// A catalog record.
struct CatalogEntry {
  std::string title;
  std::string author;
  std::string call_number;  ///< canonical
  std::string home_bookcase;
};

/// Where a call number should be, as far as the library representation knows.
struct BookcaseLocation {
  std::string bookcase;
  std::string building;
  std::string floor;
  MapPose pose;
  std::string first_call_number;  ///< the bookcase's first code the decision used
};

/// One code the robot read on a shelf.
struct Observation {
  std::string bookcase;
  int module = 0;
  int shelf = 0;
  std::string call_number;
  double seen_at = 0.0;  ///< seconds, on the clock of whoever observed
  /// m, the label's centre from the module's left inner side; nullopt when not known
  std::optional<double> position{};
};

/// An open library database. Every write is one transaction: a crash leaves the file as it
/// was before the write or after it, never between.
class LibraryDatabase {
 public:
  /// Creates a new database at `path` with the layout of `library`.
  /// @throws InputError when the file already exists or cannot be created.
  static LibraryDatabase create(const std::filesystem::path& path, const LibraryDescription& library);
  /// Opens an existing database; one of schema version 2 is brought to version 3 (observations
  /// gain their position along the shelf). @throws InputError when it is missing, not SQLite,
  /// or not a librarian database (wrong schema), naming the file.
  static LibraryDatabase open(const std::filesystem::path& path);

  LibraryDatabase(LibraryDatabase&&) noexcept;
  LibraryDatabase& operator=(LibraryDatabase&&) noexcept;
  ~LibraryDatabase();

  /// Adds catalog entries (all or none). @throws InputError for an invalid call number or an
  /// unknown home bookcase, naming the entry.
  void add_to_catalog(const std::vector<CatalogEntry>& entries);
  /// Entries whose title equals `title`, ignoring case and surrounding spaces.
  std::vector<CatalogEntry> find_title(const std::string& title) const;
  std::optional<CatalogEntry> find_call_number(const lcc::CallNumber& number) const;
  std::size_t catalog_size() const;

  /// The bookcase that should hold `number`: the last one whose first call number is not
  /// after it. nullopt when the number comes before every known first code.
  std::optional<BookcaseLocation> locate(const lcc::CallNumber& number) const;
  /// The first call number the database holds for `bookcase` (canonical), nullopt when none.
  /// @throws InputError for an unknown bookcase.
  std::optional<std::string> first_call_number(const std::string& bookcase) const;
  /// Sets a bookcase's first call number (by hand, or from observation).
  void set_first_call_number(const std::string& bookcase, const lcc::CallNumber& number);
  /// Records codes the robot read (all or none).
  void record_observations(const std::vector<Observation>& observations);
  /// What was seen on one shelf, oldest first.
  std::vector<Observation> observations(const std::string& bookcase, int module, int shelf) const;

  const std::filesystem::path& path() const { return path_; }

 private:
  LibraryDatabase(sqlite3* db, std::filesystem::path path);
  struct Statement;
  class Transaction;
  void execute(const char* sql) const;
  bool has_bookcase(const std::string& id) const;
  void migrate_from_version_2();

  sqlite3* db_ = nullptr;
  std::filesystem::path path_;
};

}  // namespace librarian::library
