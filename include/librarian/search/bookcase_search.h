#pragma once
/// @file
/// The search for a book in its bookcase (paper 001, section 3.3, Figure 5), taking advantage
/// of the shelf order: check the bookcase by the first codes of its uppermost shelf with
/// books; find the module by the first codes of its bottom shelf; find the shelf by the first
/// code of each shelf from the bottom up; sweep along the shelf. Decisions wait for a
/// configurable few codes that agree, so one misplaced book does not mislead them; a book not
/// where it should be is looked for in a small area around where it should be. What is read
/// goes into the library database, and what the database already knows of a bookcase takes
/// the next search straight to the shelf.

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "librarian/lcc/call_number.h"
#include "librarian/library/library_database.h"
#include "librarian/library/library_description.h"
#include "librarian/search/shelf_viewer.h"

namespace librarian::search {

/// How the search decides.
struct SearchOptions {
  /// The papers' "few": a decision takes the majority of the first `few` sure codes of a view
  /// (or of the last `few` of a sweep). 1 trusts every code. In [1, 9].
  int few = 3;
  /// A reading with a lower confidence is unsure: it is looked at again from closer, and if
  /// still unsure it decides nothing. In [0, 1].
  double sure_confidence = 0.8;
  /// m along the shelf, each side of where the book should be: the width of the area searched
  /// when it is not there. In [0, 2].
  double neighbourhood_half_width = 0.3;
  /// Shelves above and below the predicted one that the area covers. In [0, 3].
  int neighbourhood_shelves = 1;
  /// Bookcases the search may visit, the predicted one included, when the first codes send it
  /// to the previous or the next one. In [1, 20].
  int max_bookcases = 3;
  /// Whether what the database holds of the bookcase (codes seen, and where) may take the
  /// search straight to the shelf. A memory that proves wrong falls back to the full search.
  bool use_memory = true;
  /// m, how far left of a remembered code's place the sweep starts. In [0, 1].
  double memory_margin = 0.1;
};

/// @throws InputError naming the field that is out of range.
void check_search_options(const SearchOptions& options);

enum class SearchVerdict {
  found,            ///< where the shelf order puts it
  misplaced_found,  ///< in the area around where it should be
  absent,           ///< not where it should be, nor around it
  out_of_reach,     ///< it would stand on a shelf the robot cannot see (`predicted`)
};

const char* to_string(SearchVerdict verdict);

/// What the search found, and what it cost.
struct SearchResult {
  std::string target;  ///< canonical call number
  SearchVerdict verdict = SearchVerdict::absent;
  std::optional<ShelfPlace> place;  ///< where the book stands, when found
  SeenLabel label;                  ///< its label there, when found
  /// Where the shelf order says it should be (the last place the search decided on).
  std::optional<ShelfPlace> predicted;
  double predicted_position = 0.0;  ///< m along `predicted`
  int views = 0;                    ///< single views taken
  int sweeps = 0;
  int closer_looks = 0;
  int labels_read = 0;       ///< labels the viewer returned, closer looks included
  bool from_memory = false;  ///< the database's memory found it without the full search
  std::vector<std::string> bookcases_visited;
  std::vector<std::string> steps;  ///< each decision, for people
  /// Sure codes read, as recorded in the database.
  std::vector<library::Observation> observations;
};

nlohmann::json to_json(const SearchResult& result);

/// The search of paper 001, starting at the bookcase the database locates the target in (or
/// the first bookcase, when the target comes before every known first code). Records the sure
/// codes it read in `database` when it ends (in one transaction; a search the viewer's
/// exception ends records nothing), and corrects a bookcase's first code when it reads
/// another one there.
/// @throws InputError when the library has no bookcases or the database does not know one of
/// them; whatever the viewer throws.
SearchResult search_book(const library::LibraryDescription& library, library::LibraryDatabase& database,
                         const lcc::CallNumber& target, ShelfViewer& viewer, const SearchOptions& options = {});

/// The naive baseline: every shelf of the predicted bookcase swept left to right, shelf by
/// shelf from the top of the first module, until the book is read. It records nothing.
SearchResult naive_search(const library::LibraryDescription& library, const library::LibraryDatabase& database,
                          const lcc::CallNumber& target, ShelfViewer& viewer, const SearchOptions& options = {});

}  // namespace librarian::search
