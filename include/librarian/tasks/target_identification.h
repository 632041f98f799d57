#pragma once
/// @file
/// Which label in view is the book sought: by its reading, else as the search reasons with
/// the shelf order of its neighbours (paper 001, section 3.3).

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "librarian/vision/label_reader.h"
#include "librarian/vision/label_segmentation.h"

namespace librarian::tasks {

/// What was read on one label: the catalog entry it matched, if any, and the text as read.
struct SeenLabel {
  std::optional<std::string> entry;
  std::string as_read;
};

/// The target (call number `canonical`) among labels seen left to right: the one whose entry
/// it is; else the unread label whose neighbours read as the target's neighbours in the
/// catalog's shelf order (`catalog_in_order`), both exactly, or one exactly and the other
/// within `kNearNeighbourShare` of its characters; else, in a run of unread labels between
/// two read exactly with as many labels as the catalog has books between those two, the one
/// at the target's place in that order; else the reading nearest the call number
/// (lcc::nearest_to_sought).
std::optional<std::size_t> identify_target(const std::vector<SeenLabel>& labels, const std::string& canonical,
                                           const std::vector<std::string>& catalog_in_order);

/// Share of a catalog neighbour's characters its misread label may miss and still stand for
/// it in identify_target (0.4: 40%).
inline constexpr double kNearNeighbourShare = 0.4;

/// The target among `labels` of `image`, read left to right with `reader` until one reads
/// as `canonical`; else identify_target over every reading. `seen` gets each reading's text,
/// quoted and comma-separated, for the message of a failure; `texts`, when given, each
/// reading's text in the order of `labels` (as far as the reading went).
std::optional<std::size_t> read_until_target(const std::vector<vision::LabelQuad>& labels, const cv::Mat& image,
                                             const std::string& canonical,
                                             const std::vector<std::string>& catalog_in_order,
                                             const vision::LabelReader& reader, std::string& seen,
                                             std::vector<std::string>* texts = nullptr);

/// The labels of a view by shelf, each shelf's left to right: a label joins the row whose
/// last label's centre is within a label's height of its own, else starts a row of its own.
std::vector<std::vector<std::size_t>> shelf_rows(const std::vector<vision::LabelQuad>& labels);

/// Each label's catalog entry with what the shelf order says of those the catalog did not
/// take (lcc::entries_from_shelf_order over each shelf row of `labels`, left to right);
/// `entries[i]` is label i's match against the catalog, if any.
std::vector<std::optional<std::string>> entries_by_shelf_order(const std::vector<vision::LabelQuad>& labels,
                                                               const std::vector<std::optional<std::string>>& entries,
                                                               const std::vector<std::string>& catalog_in_order);

}  // namespace librarian::tasks
