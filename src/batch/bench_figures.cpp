#include "librarian/batch/bench_figures.h"

#include <cmath>
#include <map>
#include <utility>

#include <fmt/format.h>

#include "librarian/batch/statistics.h"
#include "librarian/common/error.h"

namespace librarian::batch {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const nlohmann::json& result_of(const nlohmann::json& row) {
  static const nlohmann::json none;
  return row.contains("result") && row["result"].is_object() ? row["result"] : none;
}

double number_at(const nlohmann::json& object, const std::vector<std::string>& path, double fallback = kNaN) {
  const nlohmann::json* at = &object;
  for (const std::string& key : path) {
    if (!at->is_object() || !at->contains(key)) return fallback;
    at = &(*at)[key];
  }
  return at->is_number() ? at->get<double>() : fallback;
}

BenchFigure named(const std::string& name, const std::string& title, FigureKind kind, double value,
                  const std::string& unit = "") {
  BenchFigure f;
  f.name = name;
  f.title = title;
  f.kind = kind;
  f.value = value;
  f.unit = unit;
  return f;
}

BenchFigure rate(const std::string& name, const std::string& title, int successes, int trials, double papers = kNaN) {
  BenchFigure f = named(name, title, FigureKind::rate, trials ? static_cast<double>(successes) / trials : kNaN);
  f.successes = successes;
  f.trials = trials;
  f.papers = papers;
  return f;
}

BenchFigure lower_better(const std::string& name, const std::string& title, double value, double relative,
                         double absolute, const std::string& unit, double papers = kNaN) {
  BenchFigure f = named(name, title, FigureKind::lower_better, value, unit);
  f.relative_tolerance = relative;
  f.absolute_tolerance = absolute;
  f.papers = papers;
  return f;
}

BenchFigure reported(const std::string& name, const std::string& title, double value, const std::string& unit) {
  return named(name, title, FigureKind::reported, value, unit);
}

void grasp_figures(const std::string& b, const std::vector<const nlohmann::json*>& rows,
                   std::vector<BenchFigure>& out) {
  int within = 0, held = 0, beyond = 0, refused = 0;
  double time_s = 0.0, width_cm = 0.0;
  std::map<std::string, bool> held_by_key, refused_by_key;
  for (const nlohmann::json* row : rows) {
    const nlohmann::json& r = result_of(*row);
    const std::string key = row->value("key", "");
    if (r.value("beyond_limits", false)) {
      ++beyond;
      const bool right = r.value("refused", false) && r.value("failure", "") != "refused_out_of_reach";
      refused += right ? 1 : 0;
      refused_by_key[key] = right;
      continue;
    }
    ++within;
    held_by_key[key] = row->value("success", false);
    if (!row->value("success", false)) continue;
    ++held;
    time_s += number_at(r, {"time_s"}, 0.0);
    width_cm += number_at(r, {"book_width_cm"}, 0.0);
  }
  out.push_back(rate(b + ".success", "grasp success, books within the limits", held, within));
  out.back().outcomes = held_by_key;
  if (beyond > 0) {
    out.push_back(rate(b + ".refusals", "books beyond the limits refused", refused, beyond));
    out.back().outcomes = refused_by_key;
  }
  out.push_back(lower_better(b + ".s_per_cm", "grasp time per cm of book (successes, simulated)",
                             width_cm > 0.0 ? time_s / width_cm : kNaN, 0.10, 0.0, "s", 1.5));
  out.push_back(lower_better(b + ".time_s", "grasp time, mean of the successes (simulated)",
                             held ? time_s / held : kNaN, 0.10, 0.0, "s"));
}

void read_figures(const std::string& b, const std::vector<const nlohmann::json*>& rows, std::vector<BenchFigure>& out) {
  int labels = 0, read_fully = 0, true_labels = 0, matched = 0;
  int confident = 0, confident_right = 0, confident_catalog = 0, confident_catalog_right = 0;
  double wrong = 0.0, ms = 0.0;
  for (const nlohmann::json* row : rows) {
    const nlohmann::json& r = result_of(*row);
    const int n = static_cast<int>(number_at(r, {"ocr", "as_read", "labels"}, 0.0));
    labels += n;
    read_fully += static_cast<int>(std::lround(number_at(r, {"ocr", "as_read", "read_fully"}, 0.0) * n));
    wrong += number_at(r, {"ocr", "as_read", "wrong_characters_per_label"}, 0.0) * n;
    ms += number_at(r, {"ocr", "ms_per_label"}, 0.0) * n;
    true_labels += static_cast<int>(number_at(r, {"segmentation", "true_labels"}, 0.0));
    matched += static_cast<int>(number_at(r, {"segmentation", "matched"}, 0.0));
    confident += static_cast<int>(number_at(r, {"ocr", "reliability", "as_read", "confident_readings"}, 0.0));
    confident_right += static_cast<int>(number_at(r, {"ocr", "reliability", "as_read", "confident_right"}, 0.0));
    confident_catalog +=
        static_cast<int>(number_at(r, {"ocr", "reliability", "with_catalog", "confident_readings"}, 0.0));
    confident_catalog_right +=
        static_cast<int>(number_at(r, {"ocr", "reliability", "with_catalog", "confident_right"}, 0.0));
  }
  out.push_back(rate(b + ".labels_read_fully", "labels read fully, as read (no catalog)", read_fully, labels, 0.50));
  out.push_back(lower_better(b + ".wrong_characters_per_label", "wrong characters a label, as read",
                             labels ? wrong / labels : kNaN, 0.25, 0.05, "", 1.3));
  out.push_back(rate(b + ".segmentation_recall", "labels segmented (recall)", matched, true_labels));
  out.push_back(lower_better(b + ".ms_per_label", "OCR time a label (wall)", labels ? ms / labels : kNaN, 0.30, 1.0,
                             "ms", 130.0));
  out.push_back(
      rate(b + ".confident_right_as_read", "readings of confidence >= 0.8 right, as read", confident_right, confident));
  out.push_back(rate(b + ".confident_right_with_catalog", "readings of confidence >= 0.8 right, with the catalog",
                     confident_catalog_right, confident_catalog));
}

void track_figures(const std::string& b, const std::vector<const nlohmann::json*>& rows,
                   std::vector<BenchFigure>& out) {
  int books = 0, tracked = 0;
  double frames = 0.0, ms = 0.0;
  for (const nlohmann::json* row : rows) {
    const nlohmann::json& r = result_of(*row);
    books += static_cast<int>(number_at(r, {"tracking", "books"}, 0.0));
    tracked += static_cast<int>(number_at(r, {"tracking", "tracked_one_id"}, 0.0));
    const double n = number_at(r, {"tracking", "frames"}, 0.0);
    frames += n;
    ms += number_at(r, {"tracking", "segmentation_tracking_ms_per_frame"}, 0.0) * n;
  }
  out.push_back(rate(b + ".tracked", "books tracked under one id over the sweep", tracked, books, 0.91));
  out.push_back(lower_better(b + ".ms_per_frame", "segmentation and tracking a frame (wall)",
                             frames > 0.0 ? ms / frames : kNaN, 0.30, 0.1, "ms", 42.0));
}

void cost_figures(const std::string& b, const std::vector<nlohmann::json>& rows, std::vector<BenchFigure>& out) {
  int completed = 0;
  double wall = 0.0, steps = 0.0, frames = 0.0, simulated = 0.0, simulated_wall = 0.0;
  std::map<std::string, bool> completed_by_key;
  for (const nlohmann::json& row : rows) {
    if (!row.contains("failure")) ++completed;
    completed_by_key[row.value("key", "")] = !row.contains("failure");
    wall += row.value("wall_s", 0.0);
    const nlohmann::json& r = result_of(row);
    const double w = number_at(r, {"simulation", "wall_s"}, 0.0);
    if (w <= 0.0) continue;
    simulated_wall += w;
    simulated += number_at(r, {"simulation", "simulated_s"}, 0.0);
    steps += number_at(r, {"simulation", "physics_steps"}, 0.0);
    frames += number_at(r, {"simulation", "rendered_frames"}, 0.0);
  }
  out.push_back(rate(b + ".completed", "episodes that gave a result (no crash, hang or error)", completed,
                     static_cast<int>(rows.size())));
  out.back().outcomes = completed_by_key;
  const double mean_wall = rows.empty() ? kNaN : wall / static_cast<double>(rows.size());
  out.push_back(reported(b + ".episodes_per_hour_per_core", "episodes an hour a core (one process each)",
                         mean_wall > 0.0 ? 3600.0 / mean_wall : kNaN, ""));
  if (simulated_wall <= 0.0) return;
  out.push_back(reported(b + ".real_time_factor", "simulated s per wall s, episodes", simulated / simulated_wall, ""));
  out.push_back(reported(b + ".physics_steps_per_s", "physics steps a wall s", steps / simulated_wall, ""));
  out.push_back(reported(b + ".rendered_frames_per_s", "frames rendered a wall s", frames / simulated_wall, ""));
}

std::string kind_text(FigureKind kind) {
  return kind == FigureKind::rate ? "rate" : kind == FigureKind::lower_better ? "lower_better" : "reported";
}

std::string value_text(const BenchFigure& f) {
  if (std::isnan(f.value)) return "-";
  if (f.kind == FigureKind::rate) return fmt::format("{:.3f} ({}/{})", f.value, f.successes, f.trials);
  const std::string number =
      std::abs(f.value) >= 100.0 ? fmt::format("{:.0f}", f.value) : fmt::format("{:.3g}", f.value);
  return f.unit.empty() ? number : number + " " + f.unit;
}

std::string papers_text(const BenchFigure& f) {
  if (std::isnan(f.papers)) return "-";
  return f.unit.empty() ? fmt::format("{:g}", f.papers) : fmt::format("{:g} {}", f.papers, f.unit);
}

// of the episodes both runs share (none: shared 0), those lost and those gained
struct Changes {
  int lost = 0, gained = 0, shared = 0;
};

Changes changes(const BenchFigure& current, const BenchFigure& base) {
  Changes c;
  for (const auto& [key, now] : current.outcomes) {
    const auto then = base.outcomes.find(key);
    if (then == base.outcomes.end()) continue;
    ++c.shared;
    c.lost += then->second && !now ? 1 : 0;
    c.gained += !then->second && now ? 1 : 0;
  }
  return c;
}

void judge_rate(const BenchFigure& current, const BenchFigure& base, FigureVerdict& v) {
  constexpr double kSignificance = 0.05;
  const Changes c = changes(current, base);
  if (c.shared > 0) {
    // the same episodes run again: only those that changed tell
    const double p = mcnemar_drop_p(c.lost, c.gained);
    v.regression = p < kSignificance;
    if (v.regression)
      v.why =
          fmt::format("{} of {} episodes lost, {} gained: McNemar P = {:.3g} < 0.05", c.lost, c.shared, c.gained, p);
    return;
  }
  const double p = fisher_drop_p(current.successes, current.trials, base.successes, base.trials);
  v.regression = p < kSignificance;
  if (v.regression)
    v.why = fmt::format("{}/{} against {}/{}: Fisher P = {:.3g} < 0.05", current.successes, current.trials,
                        base.successes, base.trials, p);
}

FigureVerdict judge(const BenchFigure& current, const BenchFigure& base) {
  FigureVerdict v{current, true, base, false, ""};
  if (std::isnan(current.value) || std::isnan(base.value)) return v;
  if (current.kind == FigureKind::rate) {
    judge_rate(current, base, v);
  } else if (current.kind == FigureKind::lower_better) {
    const double limit = base.value * (1.0 + base.relative_tolerance) + base.absolute_tolerance;
    if (current.value > limit) {
      v.regression = true;
      v.why = fmt::format("rose beyond {:.3g} (+{:.0f}% + {:g})", limit, 100.0 * base.relative_tolerance,
                          base.absolute_tolerance);
    }
  }
  return v;
}

}  // namespace

std::vector<BenchFigure> bench_figures(const std::string& benchmark, const std::vector<nlohmann::json>& rows) {
  std::map<std::string, std::vector<const nlohmann::json*>> by_kind;
  for (const nlohmann::json& row : rows) by_kind[row.value("kind", "?")].push_back(&row);
  std::vector<BenchFigure> out;
  if (by_kind.count("grasp")) grasp_figures(benchmark, by_kind["grasp"], out);
  if (by_kind.count("read")) read_figures(benchmark, by_kind["read"], out);
  if (by_kind.count("track")) track_figures(benchmark, by_kind["track"], out);
  cost_figures(benchmark, rows, out);
  return out;
}

std::vector<FigureVerdict> compare_to_baseline(const std::vector<BenchFigure>& current,
                                               const std::vector<BenchFigure>& baseline) {
  std::map<std::string, const BenchFigure*> by_name;
  for (const BenchFigure& f : baseline) by_name[f.name] = &f;
  std::vector<FigureVerdict> verdicts;
  for (const BenchFigure& f : current) {
    const auto found = by_name.find(f.name);
    verdicts.push_back(found == by_name.end() ? FigureVerdict{f, false, {}, false, ""} : judge(f, *found->second));
  }
  return verdicts;
}

std::string verdict_table(const std::vector<FigureVerdict>& verdicts) {
  std::string table = "| figure | what | this run | baseline | papers | verdict |\n|---|---|---|---|---|---|\n";
  for (const FigureVerdict& v : verdicts) {
    const std::string verdict = v.regression                             ? "REGRESSION: " + v.why
                                : !v.has_baseline                        ? "new"
                                : v.current.kind == FigureKind::reported ? "reported"
                                                                         : "ok";
    table += fmt::format("| {} | {} | {} | {} | {} | {} |\n", v.current.name, v.current.title, value_text(v.current),
                         v.has_baseline ? value_text(v.baseline) : "-", papers_text(v.current), verdict);
  }
  return table;
}

nlohmann::json to_json(const std::vector<BenchFigure>& figures) {
  const auto number = [](double v) { return std::isnan(v) ? nlohmann::json() : nlohmann::json(v); };
  nlohmann::json out = nlohmann::json::array();
  for (const BenchFigure& f : figures) {
    out.push_back({{"name", f.name},
                   {"title", f.title},
                   {"kind", kind_text(f.kind)},
                   {"value", number(f.value)},
                   {"successes", f.successes},
                   {"trials", f.trials},
                   {"relative_tolerance", f.relative_tolerance},
                   {"absolute_tolerance", f.absolute_tolerance},
                   {"papers", number(f.papers)},
                   {"unit", f.unit}});
    if (!f.outcomes.empty()) out.back()["outcomes"] = f.outcomes;
  }
  return {{"figures", out}};
}

std::vector<BenchFigure> figures_from_json(const nlohmann::json& json, const std::string& where) {
  if (!json.is_object() || !json.contains("figures") || !json["figures"].is_array())
    throw InputError(where + ": no \"figures\" array");
  std::vector<BenchFigure> figures;
  for (std::size_t i = 0; i < json["figures"].size(); ++i) {
    const nlohmann::json& j = json["figures"][i];
    const std::string at = fmt::format("{}: figures[{}]", where, i);
    try {
      BenchFigure f;
      f.name = j.at("name").get<std::string>();
      f.title = j.value("title", "");
      const std::string kind = j.at("kind").get<std::string>();
      if (kind != "rate" && kind != "lower_better" && kind != "reported")
        throw InputError(at + ".kind: '" + kind + "' is not rate, lower_better or reported");
      f.kind = kind == "rate"           ? FigureKind::rate
               : kind == "lower_better" ? FigureKind::lower_better
                                        : FigureKind::reported;
      f.value = j.at("value").is_null() ? kNaN : j.at("value").get<double>();
      f.successes = j.value("successes", 0);
      f.trials = j.value("trials", 0);
      f.relative_tolerance = j.value("relative_tolerance", 0.0);
      f.absolute_tolerance = j.value("absolute_tolerance", 0.0);
      f.papers = j.contains("papers") && j["papers"].is_number() ? j["papers"].get<double>() : kNaN;
      f.unit = j.value("unit", "");
      if (j.contains("outcomes")) f.outcomes = j.at("outcomes").get<std::map<std::string, bool>>();
      if (f.kind == FigureKind::rate && (f.trials < 0 || f.successes < 0 || f.successes > f.trials))
        throw InputError(at + ": successes must be in [0, trials]");
      if (f.relative_tolerance < 0.0 || f.absolute_tolerance < 0.0) throw InputError(at + ": a tolerance must be >= 0");
      figures.push_back(std::move(f));
    } catch (const nlohmann::json::exception& e) {
      throw InputError(at + ": " + e.what());
    }
  }
  return figures;
}

}  // namespace librarian::batch
