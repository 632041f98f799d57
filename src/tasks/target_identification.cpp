#include "librarian/tasks/target_identification.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "librarian/lcc/catalog_index.h"
#include "librarian/lcc/shelf_order.h"

namespace librarian::tasks {

std::optional<std::size_t> identify_target(const std::vector<SeenLabel>& labels, const std::string& canonical,
                                           const std::vector<std::string>& catalog_in_order) {
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i].entry == canonical) return i;
  }
  const auto at = std::find(catalog_in_order.begin(), catalog_in_order.end(), canonical);
  if (at != catalog_in_order.end() && at != catalog_in_order.begin() && at + 1 != catalog_in_order.end()) {
    const std::string& before = *(at - 1);
    const std::string& after = *(at + 1);
    for (std::size_t i = 1; i + 1 < labels.size(); ++i) {
      if (!labels[i].entry && labels[i - 1].entry == before && labels[i + 1].entry == after) return i;
    }
    // a neighbour the OCR misread too: read near its call number, and the other read exactly
    const auto near = [&](std::size_t i, const std::string& entry) {
      return labels[i].entry == entry || (!labels[i].entry && lcc::ocr_edit_cost(labels[i].as_read, entry, 0.5) <=
                                                                  kNearNeighbourShare * entry.size());
    };
    for (std::size_t i = 1; i + 1 < labels.size(); ++i) {
      if (!labels[i].entry && ((labels[i - 1].entry == before && near(i + 1, after)) ||
                               (near(i - 1, before) && labels[i + 1].entry == after))) {
        return i;
      }
    }
  }
  // a run of unread labels between two read ones, as many as the catalog has books between
  // those two: the shelf's order puts the target at its place in the run (its neighbour was
  // misread as well, beyond the near rule)
  std::vector<std::optional<std::string>> matched;
  for (const SeenLabel& label : labels) matched.push_back(label.entry);
  const std::vector<std::optional<std::string>> placed = lcc::entries_from_shelf_order(matched, catalog_in_order);
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (!labels[i].entry && placed[i] == canonical) return i;
  }
  // a label that matched a catalog entry (not the target's) is another book's
  std::vector<bool> other_book(labels.size());
  std::vector<std::string> as_read(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) {
    other_book[i] = labels[i].entry.has_value();
    as_read[i] = labels[i].as_read;
  }
  return lcc::nearest_to_sought(as_read, other_book, canonical);
}

std::optional<std::size_t> read_until_target(const std::vector<vision::LabelQuad>& labels, const cv::Mat& image,
                                             const std::string& canonical,
                                             const std::vector<std::string>& catalog_in_order,
                                             const vision::LabelReader& reader, std::string& seen,
                                             std::vector<std::string>* texts) {
  std::vector<SeenLabel> readings;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const vision::LabelReading reading = reader.read(image, labels[i]);
    seen += (seen.empty() ? "" : ", ") + std::string("'") + reading.text() + "'";
    if (texts) texts->push_back(reading.text());
    spdlog::debug("label {} at x {:.0f}-{:.0f} px: '{}' (as read '{}'), confidence {:.2f}", i, labels[i].corners[0].x,
                  labels[i].corners[1].x, reading.text(), reading.as_read(), reading.confidence);
    if (reading.text() == canonical) return i;
    readings.push_back({reading.catalog_entry, reading.as_read()});
  }
  return identify_target(readings, canonical, catalog_in_order);
}

std::vector<std::vector<std::size_t>> shelf_rows(const std::vector<vision::LabelQuad>& labels) {
  std::vector<cv::Point2f> centre(labels.size());
  std::vector<double> height(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const auto& c = labels[i].corners;
    centre[i] = 0.25F * (c[0] + c[1] + c[2] + c[3]);
    height[i] = 0.5 * (cv::norm(c[3] - c[0]) + cv::norm(c[2] - c[1]));
  }
  std::vector<std::size_t> by_x(labels.size());
  for (std::size_t i = 0; i < by_x.size(); ++i) by_x[i] = i;
  std::sort(by_x.begin(), by_x.end(), [&](std::size_t a, std::size_t b) { return centre[a].x < centre[b].x; });
  std::vector<std::vector<std::size_t>> rows;
  for (std::size_t i : by_x) {
    const auto row = std::find_if(rows.begin(), rows.end(), [&](const std::vector<std::size_t>& r) {
      return std::abs(centre[r.back()].y - centre[i].y) < std::max(height[r.back()], height[i]);
    });
    if (row == rows.end()) {
      rows.push_back({i});
    } else {
      row->push_back(i);
    }
  }
  return rows;
}

std::vector<std::optional<std::string>> entries_by_shelf_order(const std::vector<vision::LabelQuad>& labels,
                                                               const std::vector<std::optional<std::string>>& entries,
                                                               const std::vector<std::string>& catalog_in_order) {
  std::vector<std::optional<std::string>> placed(labels.size());
  for (const std::vector<std::size_t>& row : shelf_rows(labels)) {
    std::vector<std::optional<std::string>> matched;
    for (std::size_t i : row) matched.push_back(entries[i]);
    const std::vector<std::optional<std::string>> row_entries =
        lcc::entries_from_shelf_order(matched, catalog_in_order);
    for (std::size_t k = 0; k < row.size(); ++k) placed[row[k]] = row_entries[k];
  }
  return placed;
}

}  // namespace librarian::tasks
