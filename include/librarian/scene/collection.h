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

/// `count` distinct call numbers in shelf order, drawn in runs: a class (letters, number,
/// sometimes a decimal) shared by several books, cutters that share their letter and start
/// within a run, years, and now and then a multi-volume set. Deterministic for a seed.
std::vector<CollectionItem> generate_collection(std::size_t count, std::uint64_t seed);

}  // namespace librarian::scene
