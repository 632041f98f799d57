#include "librarian/batch/summary.h"

#include <numeric>
#include <utility>

#include <fmt/format.h>

namespace librarian::batch {

std::string failure_of(const nlohmann::json& row) {
  if (row.contains("failure") && row["failure"].is_string()) return row["failure"].get<std::string>().substr(0, 24);
  if (row.value("success", false)) return "";
  const nlohmann::json& result = row.contains("result") ? row["result"] : nlohmann::json();
  if (result.is_object() && result.contains("failure") && result["failure"].is_string())
    return result["failure"].get<std::string>();
  return "failed";
}

std::vector<EpisodeGroup> group_by_kind_and_scene(const std::vector<nlohmann::json>& rows) {
  std::map<std::pair<std::string, std::string>, EpisodeGroup> by;
  for (const nlohmann::json& row : rows) {
    const std::string kind = row.value("kind", "?"), scene = row.value("scene", "?");
    EpisodeGroup& g = by[{kind, scene}];
    g.kind = kind;
    g.scene = scene;
    ++g.episodes;
    if (row.value("success", false)) {
      ++g.successes;
      const nlohmann::json& result = row["result"];
      if (result.is_object() && result.contains("time_s") && result["time_s"].is_number())
        g.success_times_s.push_back(result["time_s"].get<double>());
    } else {
      ++g.failures[failure_of(row)];
    }
  }
  std::vector<EpisodeGroup> groups;
  for (auto& [name, group] : by) groups.push_back(std::move(group));
  return groups;
}

std::string summary_table(const std::vector<nlohmann::json>& rows) {
  std::string table =
      "| episodes | kind, scene | success | mean time (successes) | failures |\n|---|---|---|---|---|\n";
  for (const EpisodeGroup& g : group_by_kind_and_scene(rows)) {
    std::string failures;
    for (const auto& [code, n] : g.failures) failures += fmt::format("{}{} {}", failures.empty() ? "" : ", ", code, n);
    const double total = std::accumulate(g.success_times_s.begin(), g.success_times_s.end(), 0.0);
    table += fmt::format("| {} | {} {} | {}/{} ({:.2f}) | {} | {} |\n", g.episodes, g.kind, g.scene, g.successes,
                         g.episodes, g.episodes ? static_cast<double>(g.successes) / g.episodes : 0.0,
                         g.success_times_s.empty()
                             ? std::string("-")
                             : fmt::format("{:.2f} s", total / static_cast<double>(g.success_times_s.size())),
                         failures.empty() ? "-" : failures);
  }
  return table;
}

}  // namespace librarian::batch
