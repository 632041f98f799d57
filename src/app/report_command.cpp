#include "librarian/app/report_command.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <numeric>

#include <fmt/format.h>

#include "librarian/app/cli.h"
#include "librarian/app/plot.h"
#include "librarian/batch/results_file.h"
#include "librarian/batch/statistics.h"
#include "librarian/batch/summary.h"
#include "librarian/common/atomic_file.h"
#include "librarian/common/error.h"

namespace librarian::app {
namespace {

const cv::Scalar kSuccessColour(180, 119, 31);  // BGR of a steady blue
const cv::Scalar kFailureColour(40, 39, 214);   // red
const cv::Scalar kPapersColour(14, 127, 255);   // orange
const cv::Scalar kTargetColour(44, 160, 44);    // green

// the parts of a row the plots use
struct Episode {
  std::string kind, scene;
  bool success = false;
  double wall_s = 0.0;
  double time_s = std::numeric_limits<double>::quiet_NaN();         // simulated, from the result
  double book_width_cm = std::numeric_limits<double>::quiet_NaN();  // grasp: the referee's
  int labels = 0, labels_read_fully = 0;                            // read: the labels as read
};

double number_or_nan(const nlohmann::json& object, const char* key) {
  if (!object.is_object() || !object.contains(key) || !object[key].is_number())
    return std::numeric_limits<double>::quiet_NaN();
  return object[key].get<double>();
}

Episode episode_of(const nlohmann::json& row) {
  Episode e;
  e.kind = row.value("kind", "?");
  e.scene = std::filesystem::path(row.value("scene", "?")).stem().string();
  e.success = row.value("success", false);
  e.wall_s = row.value("wall_s", 0.0);
  const nlohmann::json& result = row.contains("result") ? row["result"] : nlohmann::json();
  e.time_s = number_or_nan(result, "time_s");
  e.book_width_cm = number_or_nan(result, "book_width_cm");
  if (result.is_object() && result.contains("ocr") && result["ocr"].contains("as_read")) {
    const nlohmann::json& as_read = result["ocr"]["as_read"];
    e.labels = as_read.value("labels", 0);
    e.labels_read_fully = static_cast<int>(std::lround(as_read.value("read_fully", 0.0) * e.labels));
  }
  return e;
}

// successes of trials, per category in first-seen order
struct Tally {
  std::vector<std::string> names;
  std::map<std::string, std::pair<int, int>> counts;
  void add(const std::string& name, int successes, int trials) {
    if (!counts.count(name)) names.push_back(name);
    counts[name].first += successes;
    counts[name].second += trials;
  }
};

// a rate per category as bars with their 95% Wilson intervals
PlotSeries rate_bars(const Tally& tally, const std::string& name) {
  PlotSeries bars{name, {}, {}, kSuccessColour, PlotStyle::bars};
  for (std::size_t i = 0; i < tally.names.size(); ++i) {
    const auto [successes, trials] = tally.counts.at(tally.names[i]);
    const batch::RateInterval interval = batch::wilson_interval(successes, trials);
    bars.x.push_back(static_cast<double>(i));
    bars.y.push_back(trials ? static_cast<double>(successes) / trials : 0.0);
    bars.y_low.push_back(interval.low);
    bars.y_high.push_back(interval.high);
  }
  return bars;
}

// the categories as rows, as many as there are, so that long names never overlap
PlotOptions rate_options(const std::string& title, const std::string& y_label, const Tally& tally) {
  PlotOptions options;
  options.title = title;
  options.y_label = y_label;
  options.category_rows = true;
  options.height = std::clamp(150 + 34 * static_cast<int>(tally.names.size()), 300, 4000);
  for (const std::string& name : tally.names) {
    const auto [successes, trials] = tally.counts.at(name);
    options.x_categories.push_back(fmt::format("{} ({}/{})", name, successes, trials));
  }
  options.y_min = 0.0;
  options.y_max = 1.05;
  return options;
}

// a histogram's bins from 0: about 20 of a width that is a whole number of `step`s
struct Bins {
  double width = 1.0;
  int count = 1;
};

Bins bins_for(const std::vector<double>& values, double step) {
  const double high = values.empty() ? 0.0 : *std::max_element(values.begin(), values.end());
  Bins bins;
  bins.width = std::max(step, std::ceil(high / 20.0 / step) * step);
  bins.count = std::max(1, static_cast<int>(std::ceil((high + 1e-9) / bins.width)));
  return bins;
}

// a histogram's bars: the counts of `values` in `bins`
PlotSeries histogram(const std::vector<double>& values, const Bins& bins, const std::string& name,
                     const cv::Scalar& colour) {
  PlotSeries bars{name, {}, {}, colour, PlotStyle::bars};
  std::vector<double> counts(static_cast<std::size_t>(bins.count), 0.0);
  for (double v : values) {
    const int bin = std::clamp(static_cast<int>(std::floor(v / bins.width)), 0, bins.count - 1);
    counts[static_cast<std::size_t>(bin)] += 1.0;
  }
  for (int i = 0; i < bins.count; ++i) {
    bars.x.push_back((i + 0.5) * bins.width);
    bars.y.push_back(counts[static_cast<std::size_t>(i)]);
  }
  return bars;
}

PlotOptions histogram_options(const std::string& title, const std::string& x_label) {
  PlotOptions options;
  options.title = title;
  options.x_label = x_label;
  options.y_label = "episodes";
  return options;
}

// a plot the page shows: its file and caption
struct Figure {
  std::string file, caption;
};

class ReportWriter {
 public:
  ReportWriter(std::vector<Episode> episodes, std::filesystem::path folder)
      : episodes_(std::move(episodes)), folder_(std::move(folder)) {}

  void plot(const std::string& file, const std::string& caption, const std::vector<PlotSeries>& series,
            const PlotOptions& options) {
    write_plot(folder_ / file, series, options);
    figures_.push_back({file, caption});
  }
  const std::vector<Figure>& figures() const { return figures_; }

  void success_by_scene();
  void grasp_success_by_width();
  void grasp_time_distribution();
  void grasp_time_per_cm();
  void labels_read_by_scene();
  void wall_time();

 private:
  std::vector<const Episode*> of_kind(const std::string& kind) const {
    std::vector<const Episode*> out;
    for (const Episode& e : episodes_)
      if (e.kind == kind) out.push_back(&e);
    return out;
  }

  std::vector<Episode> episodes_;
  std::filesystem::path folder_;
  std::vector<Figure> figures_;
};

void ReportWriter::success_by_scene() {
  Tally tally;
  for (const Episode& e : episodes_) tally.add(e.kind + ": " + e.scene, e.success ? 1 : 0, 1);
  PlotOptions options = rate_options("Episode success by kind and scene", "success rate", tally);
  plot("success_by_scene.png",
       "Success by kind and scene, with 95% Wilson intervals (a read episode succeeds when it gives a result).",
       {rate_bars(tally, "success rate, 95% interval")}, options);
}

void ReportWriter::grasp_success_by_width() {
  Tally tally;
  std::vector<std::pair<int, const Episode*>> binned;
  for (const Episode* e : of_kind("grasp")) {
    if (std::isfinite(e->book_width_cm)) binned.emplace_back(static_cast<int>(std::floor(e->book_width_cm)), e);
  }
  if (binned.empty()) return;
  std::sort(binned.begin(), binned.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [bin, e] : binned) tally.add(fmt::format("{}-{} cm", bin, bin + 1), e->success ? 1 : 0, 1);
  PlotOptions options = rate_options("Grasp success by the book's width", "success rate", tally);
  options.x_label = "book width (cm), episodes";
  plot("grasp_success_by_width.png", "Grasp success by the book's width (1 cm bins), with 95% Wilson intervals.",
       {rate_bars(tally, "success rate, 95% interval")}, options);
}

void ReportWriter::grasp_time_distribution() {
  std::vector<double> all, successes;
  for (const Episode* e : of_kind("grasp")) {
    if (!std::isfinite(e->time_s)) continue;
    all.push_back(e->time_s);
    if (e->success) successes.push_back(e->time_s);
  }
  if (all.empty()) return;
  const Bins bins = bins_for(all, 0.5);
  // the failures' bars are the whole minus the successes drawn over it
  plot("grasp_time_distribution.png", "How long grasps took, in simulated time: successes over failures.",
       {histogram(all, bins, "failures", kFailureColour), histogram(successes, bins, "successes", kSuccessColour)},
       histogram_options("Grasp time (simulated)", "episode time (s)"));
}

void ReportWriter::grasp_time_per_cm() {
  PlotSeries held{"held books", {}, {}, kSuccessColour, PlotStyle::points};
  double widest = 0.0;
  for (const Episode* e : of_kind("grasp")) {
    if (!e->success || !std::isfinite(e->time_s) || !std::isfinite(e->book_width_cm)) continue;
    held.x.push_back(e->book_width_cm);
    held.y.push_back(e->time_s);
    widest = std::max(widest, e->book_width_cm);
  }
  if (held.x.empty()) return;
  const double right = std::ceil(widest + 0.5);
  PlotSeries papers{"papers: 1.5 s per cm", {0.0, right}, {0.0, 1.5 * right}, kPapersColour};
  PlotSeries target{"target: 1.2 s per cm", {0.0, right}, {0.0, 1.2 * right}, kTargetColour};
  PlotOptions options;
  options.title = "Grasp time against the book's width";
  options.x_label = "book width (cm)";
  options.y_label = "grasp time (s)";
  plot("grasp_time_per_cm.png", "Grasp time of each held book against its width, beside the papers' 1.5 s per cm.",
       {held, papers, target}, options);
}

void ReportWriter::labels_read_by_scene() {
  Tally tally;
  for (const Episode* e : of_kind("read")) tally.add(e->scene, e->labels_read_fully, e->labels);
  if (tally.names.empty()) return;
  PlotOptions options = rate_options("Labels read fully, as read (no catalog)", "labels read fully", tally);
  options.horizontal_lines = {{0.5, "papers 0.50"}};
  plot("labels_read_by_scene.png", "Labels read fully by scene (labels read fully / labels), with 95% intervals.",
       {rate_bars(tally, "labels read fully, 95% interval")}, options);
}

void ReportWriter::wall_time() {
  std::vector<double> walls;
  for (const Episode& e : episodes_) walls.push_back(e.wall_s);
  plot("wall_time.png", "Wall time of each episode's process: what a batch costs.",
       {histogram(walls, bins_for(walls, 1.0), "episodes", kSuccessColour)},
       histogram_options("Wall time per episode", "wall time (s)"));
}

std::string escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string summary_html(const std::vector<nlohmann::json>& rows) {
  std::string html =
      "<table>\n<tr><th>kind</th><th>scene</th><th>episodes</th><th>successes</th><th>rate (95% interval)</th>"
      "<th>mean time of successes</th><th>failures</th></tr>\n";
  for (const batch::EpisodeGroup& g : batch::group_by_kind_and_scene(rows)) {
    const batch::RateInterval interval = batch::wilson_interval(g.successes, g.episodes);
    std::string failures;
    for (const auto& [code, n] : g.failures) failures += fmt::format("{}{} {}", failures.empty() ? "" : ", ", code, n);
    const double total = std::accumulate(g.success_times_s.begin(), g.success_times_s.end(), 0.0);
    html += fmt::format(
        "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.2f} ({:.2f}-{:.2f})</td><td>{}</td><td>{}</td></tr>\n",
        escaped(g.kind), escaped(g.scene), g.episodes, g.successes,
        g.episodes ? static_cast<double>(g.successes) / g.episodes : 0.0, interval.low, interval.high,
        g.success_times_s.empty() ? "-"
                                  : fmt::format("{:.2f} s", total / static_cast<double>(g.success_times_s.size())),
        failures.empty() ? "-" : escaped(failures));
  }
  return html + "</table>\n";
}

std::string failures_html(const std::vector<nlohmann::json>& rows) {
  std::string html;
  int listed = 0;
  for (const nlohmann::json& row : rows) {
    if (row.value("success", false)) continue;
    if (++listed > 100) break;
    const nlohmann::json& result = row.contains("result") ? row["result"] : nlohmann::json();
    const std::string reason = result.is_object() ? result.value("reason", "") : row.value("stderr_tail", "");
    html += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td></tr>\n", escaped(row.value("key", "?")),
                        escaped(batch::failure_of(row)), escaped(reason));
  }
  if (html.empty()) return "<p>None.</p>\n";
  return "<table>\n<tr><th>episode</th><th>failure</th><th>reason</th></tr>\n" + html + "</table>\n" +
         (listed > 100 ? "<p>The first 100 are listed.</p>\n" : "");
}

// the page; its script counts the plots that loaded, so that a headless browser can tell
std::string page_html(const std::vector<nlohmann::json>& rows, const std::vector<Figure>& figures,
                      const std::vector<std::string>& sources) {
  std::string names;
  for (const std::string& source : sources) names += (names.empty() ? "" : ", ") + escaped(source);
  std::string plots;
  for (const Figure& f : figures) {
    plots += fmt::format("<figure><img class=\"plot\" src=\"{}\" alt=\"{}\"><figcaption>{}</figcaption></figure>\n",
                         escaped(f.file), escaped(f.caption), escaped(f.caption));
  }
  return fmt::format(R"(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>Batch report</title>
<style>
body {{ font-family: sans-serif; margin: 2em; max-width: 70em; }}
table {{ border-collapse: collapse; margin-bottom: 1.5em; }}
th, td {{ border: 1px solid #bbb; padding: 0.25em 0.6em; text-align: left; }}
figure {{ margin: 1.5em 0; }}
img.plot {{ max-width: 100%; }}
</style>
</head>
<body>
<h1>Batch report</h1>
<p>{} episodes from {}.</p>
<p id="plots-status">Plots: loading.</p>
<h2>Summary</h2>
{}<h2>Plots</h2>
{}<h2>Failures</h2>
{}<script>
window.addEventListener("load", function () {{
  var plots = document.querySelectorAll("img.plot");
  var shown = 0;
  plots.forEach(function (p) {{ if (p.complete && p.naturalWidth > 0) shown += 1; }});
  document.body.setAttribute("data-plots-shown", shown + " of " + plots.length);
  document.getElementById("plots-status").textContent = "Plots: " + shown + " of " + plots.length + " shown.";
}});
</script>
</body>
</html>
)",
                     rows.size(), names, summary_html(rows), plots, failures_html(rows));
}

}  // namespace

BatchReport write_batch_report(const std::vector<nlohmann::json>& rows, const std::filesystem::path& folder,
                               const std::vector<std::string>& sources) {
  if (rows.empty()) throw InputError("report: the results hold no episodes");
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error) throw InputError(folder.string() + ": cannot create the report's folder: " + error.message());
  std::vector<Episode> episodes;
  for (const nlohmann::json& row : rows) episodes.push_back(episode_of(row));
  ReportWriter writer(std::move(episodes), folder);
  writer.success_by_scene();
  writer.grasp_success_by_width();
  writer.grasp_time_distribution();
  writer.grasp_time_per_cm();
  writer.labels_read_by_scene();
  writer.wall_time();
  BatchReport report{folder / "index.html", {}};
  for (const Figure& f : writer.figures()) report.plots.push_back(folder / f.file);
  write_file_atomically(report.page, page_html(rows, writer.figures(), sources));
  return report;
}

std::function<int()> add_report_command(CLI::App& app) {
  auto files = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  CLI::App* command = app.add_subcommand(
      "report",
      "Plots of a batch's results (success by scene and book width, grasp times, time per cm, labels read, wall "
      "time) and one HTML page that shows them with the summary and the failures.");
  command->add_option("files", *files, "Results files (JSONL) of `librarian batch` or `merge`")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_option("--out", *out, "The report's folder: index.html and the plots (PNG)")->required();
  return [files, out] {
    std::vector<nlohmann::json> rows;
    std::map<std::string, std::string> seen;  // key -> file
    for (const std::string& file : *files) {
      for (nlohmann::json& row : batch::read_results(file)) {
        const std::string key = row["key"].get<std::string>();
        if (seen.count(key)) throw InputError(fmt::format("episode {} is in {} and in {}", key, seen[key], file));
        seen[key] = file;
        rows.push_back(std::move(row));
      }
    }
    const BatchReport report = write_batch_report(rows, *out, *files);
    std::cout << batch::summary_table(rows) << "report: " << report.page.string() << " (" << report.plots.size()
              << " plots)\n";
    return static_cast<int>(kSuccess);
  };
}

}  // namespace librarian::app
