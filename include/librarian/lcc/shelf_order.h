#pragma once
/// @file
/// The shelf's order as evidence. Books stand in call-number order, so a label that could not
/// be read, between two that were, belongs to the book the catalog places between them, when
/// the count of labels and of catalog entries between the two agrees. The search of paper 001
/// reasons the same way about where a book stands.

#include <optional>
#include <string>
#include <vector>

namespace librarian::lcc {

/// `call_numbers` sorted into shelf order (lcc::compare); numbers equal in that order
/// (`QA76.7`, `QA76.70`) are kept once, as the first of them by text.
/// @throws InputError naming the first that does not parse
std::vector<std::string> in_shelf_order(std::vector<std::string> call_numbers);

/// Labels seen left to right along one shelf, each with the catalog entry its reading matched
/// (or none), and the catalog in shelf order (in_shelf_order). Returns each label's entry: its
/// own where it matched; else, where it stands in a run of unmatched labels between two
/// matched ones whose entries are exactly one more places apart in the catalog than the run
/// is long, the entry at its place in that run (the k-th label of the run is the k-th book
/// after the left one); else none. A run whose count disagrees (a book missing, one out of
/// place, a label not seen) or whose ends are out of order is left unmatched, as is one with
/// an end the catalog does not hold, or one that would take a book another label of the row
/// matched. Two books swapped with each other inside a run keep the
/// count and are taken at their places: the order cannot tell them apart.
std::vector<std::optional<std::string>> entries_from_shelf_order(const std::vector<std::optional<std::string>>& matched,
                                                                 const std::vector<std::string>& catalog_in_order);

}  // namespace librarian::lcc
