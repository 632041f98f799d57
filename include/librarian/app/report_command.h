#pragma once
/// @file
/// `librarian report`: a batch's results as plots (PNG, by PLplot) and one HTML page that
/// shows them with the summary, for a browser or a CI artefact.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

namespace librarian::app {

/// The files a report wrote into its folder.
struct BatchReport {
  std::filesystem::path page;                ///< index.html
  std::vector<std::filesystem::path> plots;  ///< the PNG files the page shows, in its order
};

/// Writes the report of `rows` (a batch's results, as read_results gives them) into `folder`:
/// success by scene with 95% Wilson intervals, grasp success by book width, the distribution
/// of grasp times, grasp time against book width beside the papers' 1.5 s per cm, the labels
/// read fully by scene, and the wall time per episode; only the plots the rows have data for.
/// Each file is written atomically; `sources` (the results files) are named on the page.
/// @throws InputError when there are no rows or the folder cannot be written.
BatchReport write_batch_report(const std::vector<nlohmann::json>& rows, const std::filesystem::path& folder,
                               const std::vector<std::string>& sources);

std::function<int()> add_report_command(CLI::App& app);

}  // namespace librarian::app
