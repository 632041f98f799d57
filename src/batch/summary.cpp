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

namespace {

void add_fetch_row(FetchFigures& f, const nlohmann::json& result) {
  const nlohmann::json truth = result.value("truth", nlohmann::json::object());
  const bool right = result.value("verdict_right", false);
  if (!truth.value("in_sight", true)) {
    ++f.out_of_sight;
    f.out_of_sight_right += right ? 1 : 0;
  } else if (!truth.value("on_shelves", false)) {
    ++f.missing;
    f.missing_right += right ? 1 : 0;
  } else if (truth.value("misplaced", false)) {
    ++f.misplaced;
    f.misplaced_right += right ? 1 : 0;
  } else {
    ++f.in_place;
    f.in_place_right += right ? 1 : 0;
  }
  if (truth.value("home_stale", false)) {
    ++f.stale;
    f.stale_right += right ? 1 : 0;
  }
  if (truth.value("on_shelves", false) && truth.value("in_sight", true) && right) {
    ++f.found;
    f.delivered += result.value("delivered_truly", false) ? 1 : 0;
  }
  f.wrong_books += result.value("wrong_book", false) ? 1 : 0;
  f.with_collisions += result.value("collisions", nlohmann::json::array()).empty() ? 0 : 1;
  const nlohmann::json times = result.value("time_s", nlohmann::json::object());
  if (times.is_object() && times.contains("search") && times["search"].is_number())
    f.search_s.push_back(times["search"].get<double>());
  if (result.contains("views") && result["views"].is_number()) f.views.push_back(result["views"].get<double>());
}

std::string ratio(int n, int of) {
  return of == 0 ? std::string("-") : fmt::format("{}/{} ({:.3f})", n, of, static_cast<double>(n) / of);
}

double mean(const std::vector<double>& values) {
  return values.empty() ? 0.0 : std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

}  // namespace

std::vector<FetchFigures> fetch_figures(const std::vector<nlohmann::json>& rows) {
  std::map<std::string, FetchFigures> by;
  for (const nlohmann::json& row : rows) {
    const std::string kind = row.value("kind", "?");
    if (kind != "fetch" && kind != "search" && kind != "naive-search") continue;
    FetchFigures& f = by[kind];
    f.kind = kind;
    const nlohmann::json& result = row.contains("result") ? row["result"] : nlohmann::json();
    if (!result.is_object() || row.contains("failure")) {
      ++f.no_result;
      continue;
    }
    add_fetch_row(f, result);
  }
  std::vector<FetchFigures> figures;
  for (auto& [kind, f] : by) figures.push_back(std::move(f));
  return figures;
}

std::string fetch_table(const std::vector<nlohmann::json>& rows) {
  const std::vector<FetchFigures> figures = fetch_figures(rows);
  if (figures.empty()) return "";
  std::string table =
      "| kind | in place found | misplaced found | missing called absent | out of sight refused | sent astray by a "
      "stale code, right | delivered (of found) | wrong book | with collisions | no result | mean search | mean views "
      "|\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const FetchFigures& f : figures) {
    table += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.1f} s | {:.1f} |\n", f.kind,
                         ratio(f.in_place_right, f.in_place), ratio(f.misplaced_right, f.misplaced),
                         ratio(f.missing_right, f.missing), ratio(f.out_of_sight_right, f.out_of_sight),
                         ratio(f.stale_right, f.stale), f.kind == "fetch" ? ratio(f.delivered, f.found) : "-",
                         f.wrong_books, f.with_collisions, f.no_result, mean(f.search_s), mean(f.views));
  }
  return table;
}

}  // namespace librarian::batch
