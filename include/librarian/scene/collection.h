#pragma once
/// @file
/// Procedural book collections: call numbers that look like a real library's (neighbours
/// share classes and cutters, volumes follow each other), with titles and authors.

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "librarian/lcc/call_number.h"

namespace librarian::scene {

/// One book of a generated collection.
struct CollectionItem {
  lcc::CallNumber call_number;
  std::string title;
  std::string author;
};

/// The form of a run's call numbers.
enum class CallNumberForm {
  common,   ///< "QA76.73 .C15 S65 1995"
  map,      ///< "G4364 .C6 1922 .S3": place cutter, date of the map, author cutter
  score,    ///< "M452 .B42 op.59 1990": composer cutter, work number, its date
  ordinal,  ///< "D570.3 77th .K5 2001": an ordinal in the class part
};

/// `count` distinct call numbers in shelf order, drawn in runs: a class (letters, number,
/// sometimes a decimal) shared by several books, cutters that share their letter and start
/// within a run, years, and now and then a multi-volume set. A `shelflisting_forms` fraction
/// of the runs (0-1) are maps, scores or ordinal classes instead (CallNumberForm), drawn from
/// a stream of their own: at 0 the collection is the one the seed gave before those forms.
/// Deterministic for a seed.
std::vector<CollectionItem> generate_collection(std::size_t count, std::uint64_t seed, double shelflisting_forms = 0.0);

}  // namespace librarian::scene
