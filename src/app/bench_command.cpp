#include "librarian/app/bench_command.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>

#include <fmt/format.h>

#include "librarian/app/batch_command.h"
#include "librarian/app/cli.h"
#include "librarian/batch/bench_figures.h"
#include "librarian/common/atomic_file.h"
#include "librarian/common/error.h"

namespace librarian::app {
namespace {

// what `librarian bench` was asked
struct BenchOptions {
  std::string suite = "scenes/bench";
  std::string baseline = "bench/baseline.json";
  std::string out = "bench-results";
  std::vector<std::string> only;
  int jobs = 2;
  double timeout = 900.0;
  bool resume = false;
  bool update_baseline = false;
  std::string gl;
};

// the benchmarks: each suite file of the folder, by name, in name order
std::vector<std::filesystem::path> suites_in(const BenchOptions& o) {
  if (!std::filesystem::is_directory(o.suite)) throw InputError("--suite " + o.suite + ": not a folder");
  std::vector<std::filesystem::path> suites;
  for (const auto& entry : std::filesystem::directory_iterator(o.suite)) {
    if (entry.path().extension() == ".yaml") suites.push_back(entry.path());
  }
  std::sort(suites.begin(), suites.end());
  if (suites.empty()) throw InputError("--suite " + o.suite + ": holds no benchmark (*.yaml)");
  if (o.only.empty()) return suites;
  std::vector<std::filesystem::path> chosen;
  for (const std::string& name : o.only) {
    const auto found = std::find_if(suites.begin(), suites.end(), [&](const auto& p) { return p.stem() == name; });
    if (found == suites.end()) throw InputError("--only " + name + ": no " + name + ".yaml in " + o.suite);
    chosen.push_back(*found);
  }
  return chosen;
}

std::vector<batch::BenchFigure> read_baseline(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": no baseline here (--update-baseline writes one)");
  const nlohmann::json json = nlohmann::json::parse(in, nullptr, false);
  if (json.is_discarded()) throw InputError(file.string() + ": not JSON");
  return batch::figures_from_json(json, file.string());
}

std::string utc_now() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

// the baseline with the figures of the benchmarks run replaced by this run's
void update_baseline(const BenchOptions& o, const std::vector<std::filesystem::path>& suites,
                     const std::vector<batch::BenchFigure>& figures) {
  std::vector<batch::BenchFigure> kept;
  if (std::filesystem::exists(o.baseline)) {
    std::set<std::string> ran;
    for (const auto& suite : suites) ran.insert(suite.stem().string() + ".");
    for (const batch::BenchFigure& f : read_baseline(o.baseline)) {
      const std::string prefix = f.name.substr(0, f.name.find('.') + 1);
      if (!ran.count(prefix)) kept.push_back(f);
    }
  }
  kept.insert(kept.end(), figures.begin(), figures.end());
  nlohmann::json json = batch::to_json(kept);
  json["written"] = utc_now();
  json["suite"] = o.suite;
  write_file_atomically(o.baseline, json.dump(2) + "\n");
  std::cout << "bench: baseline " << o.baseline << " written (" << kept.size() << " figures)\n";
}

int run_bench(const BenchOptions& o) {
  const std::vector<std::filesystem::path> suites = suites_in(o);
  // a missing or broken baseline is found before hours of episodes, not after
  std::vector<batch::BenchFigure> baseline;
  if (!o.update_baseline) baseline = read_baseline(o.baseline);
  std::vector<batch::BenchFigure> figures;
  for (const std::filesystem::path& suite : suites) {
    const std::string name = suite.stem().string();
    std::cerr << "bench: " << name << " (" << suite.string() << ")" << std::endl;
    const BatchOutcome outcome =
        run_suite(suite, {std::filesystem::path(o.out) / (name + ".jsonl"), o.resume, o.jobs, o.timeout, o.gl, "0/1"});
    if (outcome.stopped) {
      std::cerr << "bench: stopped; --resume finishes it" << std::endl;
      return kRuntimeFailure;
    }
    const std::vector<batch::BenchFigure> some = batch::bench_figures(name, outcome.rows);
    figures.insert(figures.end(), some.begin(), some.end());
  }
  const std::vector<batch::FigureVerdict> verdicts = batch::compare_to_baseline(figures, baseline);
  const std::string table = batch::verdict_table(verdicts);
  nlohmann::json run = batch::to_json(figures);
  run["written"] = utc_now();
  run["suite"] = o.suite;
  write_file_atomically(std::filesystem::path(o.out) / "figures.json", run.dump(2) + "\n");
  write_file_atomically(std::filesystem::path(o.out) / "table.md", table);
  std::cout << table;
  if (o.update_baseline) {
    update_baseline(o, suites, figures);
    return kSuccess;
  }
  const auto regressions = std::count_if(verdicts.begin(), verdicts.end(), [](const auto& v) { return v.regression; });
  if (regressions > 0) {
    std::cout << fmt::format("bench: {} of {} figures regressed against {}\n", regressions, verdicts.size(),
                             o.baseline);
    return kRuntimeFailure;
  }
  std::cout << fmt::format("bench: no regression against {} ({} figures)\n", o.baseline, verdicts.size());
  return kSuccess;
}

}  // namespace

std::function<int()> add_bench_command(CLI::App& app) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* command = app.add_subcommand(
      "bench",
      "The regression benchmarks: runs each benchmark of --suite (a batch suite file each: grasp, reading, "
      "tracking) on its evaluation seeds and prints, side by side, this run, the committed baseline and the papers' "
      "figures with the simulation's cost. Exits 1 when a success rate drops by more than chance explains for the "
      "episode count (one-sided exact binomial test at 0.05) or a time rises beyond its tolerance.");
  command->add_option("--suite", o->suite, "The benchmarks' folder: one suite YAML each (default scenes/bench)");
  command->add_option("--baseline", o->baseline, "The committed figures to hold to (default bench/baseline.json)");
  command->add_option("--out", o->out,
                      "Folder for each benchmark's results (NAME.jsonl), this run's figures.json and table.md "
                      "(default bench-results)");
  command->add_option("--only", o->only, "Run only these benchmarks (suite file names without .yaml)");
  command->add_option("--jobs", o->jobs, "Episodes at a time (default 2)")->check(CLI::Range(1, 64));
  command->add_option("--timeout", o->timeout, "s of wall time an episode may take before it is killed (default 900)")
      ->check(CLI::NonNegativeNumber);
  command->add_flag("--resume", o->resume, "Finish the results in --out, running only the episodes they lack");
  command->add_flag("--update-baseline", o->update_baseline,
                    "Write this run's figures into --baseline (those of benchmarks not run are kept)");
  command->add_option("--gl", o->gl, "GL backend of the episodes (osmesa or egl)");
  return [o] { return run_bench(*o); };
}

}  // namespace librarian::app
