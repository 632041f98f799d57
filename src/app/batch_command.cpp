#include "librarian/app/batch_command.h"

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "librarian/app/cli.h"
#include "librarian/batch/process_pool.h"
#include "librarian/batch/results_file.h"
#include "librarian/batch/shard.h"
#include "librarian/batch/summary.h"
#include "librarian/common/atomic_file.h"
#include "librarian/common/error.h"
#include "librarian/common/yaml_fields.h"
#include "librarian/evaluation/fetch_referee.h"
#include "librarian/evaluation/grasp_benchmark.h"

namespace librarian::app {
namespace {

std::atomic<bool> g_stop_batch{false};
extern "C" void on_batch_signal(int) { g_stop_batch.store(true); }

// one episode of a batch
struct Episode {
  std::string kind;   // grasp, read, track or fetch
  std::string scene;  // a scene file; empty: the built-in default
  std::uint64_t seed = 1;
  std::string book;  // grasp, fetch: the call number asked for
  int index = 0;
  int stale_bookcases = 0;  // fetch: the database's stale first codes
  std::string key() const {
    const std::string base = fmt::format("{}|{}|{}|{}", kind, scene.empty() ? "default" : scene, seed, book);
    return stale_bookcases == 0 ? base : fmt::format("{}|stale {}", base, stale_bookcases);
  }
};

// one line of a suite, or the command line's episodes
struct EpisodeSet {
  std::string kind = "grasp";
  std::string scene;
  std::uint64_t first_seed = 1;
  std::uint64_t last_seed = 1;
  int books = 1;  // grasp: the books of each seed; fetch: the requests
  evaluation::BookDraw draw = evaluation::BookDraw::nearest_view;
  bool search_only = false;  // fetch: the search's verdict alone
  bool naive = false;        // fetch: the naive baseline's search alone
  int stale_bookcases = 0;   // fetch: the database's stale first codes
};

// a fetch episode: the whole fetch, its search alone, or the naive baseline's search alone
bool is_fetch(const std::string& kind) { return kind == "fetch" || kind == "search" || kind == "naive-search"; }

// the episodes of the sets, indexed in order
std::vector<Episode> plan(const std::vector<EpisodeSet>& sets) {
  std::vector<Episode> episodes;
  for (const EpisodeSet& set : sets) {
    const std::optional<std::filesystem::path> scene =
        set.scene.empty() ? std::nullopt : std::optional<std::filesystem::path>(set.scene);
    for (std::uint64_t seed = set.first_seed; seed <= set.last_seed; ++seed) {
      if (set.kind == "fetch") {
        const std::string kind = set.naive ? "naive-search" : set.search_only ? "search" : "fetch";
        for (const std::string& book : evaluation::fetch_requests(scene, seed, set.books, set.stale_bookcases))
          episodes.push_back({kind, set.scene, seed, book, static_cast<int>(episodes.size()), set.stale_bookcases});
        continue;
      }
      if (set.kind != "grasp") {
        episodes.push_back({set.kind, set.scene, seed, "", static_cast<int>(episodes.size())});
        continue;
      }
      for (const std::string& book : evaluation::benchmark_books(scene, seed, set.books, false, set.draw))
        episodes.push_back({set.kind, set.scene, seed, book, static_cast<int>(episodes.size())});
    }
  }
  return episodes;
}

void check_kind(const std::string& kind, const std::string& where) {
  if (kind != "grasp" && kind != "read" && kind != "track" && kind != "fetch")
    throw InputError(where + ": kind must be grasp, read, track or fetch, not '" + kind + "'");
}

std::vector<EpisodeSet> load_suite(const std::filesystem::path& file) {
  const YamlFields root = YamlFields::load_file(file);
  root.allow_only({"episodes"});
  std::vector<EpisodeSet> sets;
  for (const YamlFields& e : root.sequence("episodes")) {
    e.allow_only({"kind", "scene", "seeds", "books", "draw", "search_only", "naive", "stale_bookcases"});
    EpisodeSet set;
    set.kind = e.text("kind", set.kind);
    check_kind(set.kind, file.string());
    set.scene = e.text("scene", "");
    const SeedRange range = parse_seed_range(e.text("seeds", "1..1"), file.string() + ": seeds");
    set.first_seed = range.first;
    set.last_seed = range.last;
    set.books = e.integer_in("books", 1, 1, 50);
    const std::string draw = e.text("draw", "nearest");
    if (draw != "nearest" && draw != "shelves") e.fail("draw", "must be nearest or shelves");
    set.draw = draw == "shelves" ? evaluation::BookDraw::every_shelf : evaluation::BookDraw::nearest_view;
    set.search_only = e.boolean("search_only", false);
    if (set.search_only && set.kind != "fetch") e.fail("search_only", "is for fetch episodes");
    set.naive = e.boolean("naive", false);
    if (set.naive && !set.search_only) e.fail("naive", "is for the search alone (search_only: true)");
    set.stale_bookcases = e.integer_in("stale_bookcases", 0, 0, 20);
    if (set.stale_bookcases != 0 && set.kind != "fetch") e.fail("stale_bookcases", "is for fetch episodes");
    sets.push_back(set);
  }
  if (sets.empty()) throw InputError(file.string() + ": the suite lists no episodes");
  return sets;
}

// what `librarian batch` was asked
struct BatchOptions {
  std::string suite;
  EpisodeSet set;
  int episodes = 0;
  int jobs = 1;
  std::string out;
  bool resume = false;
  double timeout = 900.0;
  std::string shard;
  std::string gl;
  std::string video;
};

// this program: each episode runs the same binary
std::string librarian_binary_path() {
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) throw RuntimeError("batch: cannot find this program's path (/proc/self/exe): " + error.message());
  return self.string();
}

// where a grasp episode's video goes, in the batch's --video folder
std::filesystem::path video_of(const Episode& e, const std::filesystem::path& folder) {
  return folder / fmt::format("episode_{:04d}_seed_{}.mp4", e.index, e.seed);
}

batch::Command command_of(const Episode& e, const EpisodeRunSettings& s) {
  batch::Command c{librarian_binary_path()};
  if (e.kind == "grasp") {
    c.insert(c.end(), {"grasp", "--seed", std::to_string(e.seed), "--book", e.book});
    if (!s.video.empty()) c.insert(c.end(), {"--video", video_of(e, s.video).string()});
  } else if (is_fetch(e.kind)) {
    // the fetch's default scene is relative to the source tree: batches name theirs
    c.insert(c.end(), {"fetch", "--seed", std::to_string(e.seed), "--book", e.book});
    if (e.kind != "fetch") c.push_back("--search-only");
    if (e.kind == "naive-search") c.push_back("--naive");
    if (e.stale_bookcases != 0) c.insert(c.end(), {"--stale-bookcases", std::to_string(e.stale_bookcases)});
  } else if (e.kind == "read") {
    c.insert(c.end(),
             {"eval-vision", "--seeds", fmt::format("{}..{}", e.seed, e.seed), "--sweep-seconds", "0", "--json"});
  } else {  // track: the reading view and the papers' tracking sweep
    c.insert(c.end(), {"eval-vision", "--seeds", fmt::format("{}..{}", e.seed, e.seed), "--json"});
  }
  if (!e.scene.empty()) c.insert(c.end(), {"--scene", e.scene});
  if (!s.gl.empty()) c.insert(c.end(), {"--gl", s.gl});
  return c;
}

// the row of a finished episode: its name, how its process ended, and its own JSON result
nlohmann::json row_of(const Episode& e, int total, const batch::Shard& shard, const batch::ProcessResult& r) {
  nlohmann::json row = {
      {"key", e.key()},        {"kind", e.kind},           {"scene", e.scene.empty() ? "default" : e.scene},
      {"seed", e.seed},        {"index", e.index},         {"episodes", total},
      {"shard", shard.text()}, {"exit_code", r.exit_code}, {"wall_s", r.wall_s}};
  if (e.kind == "grasp" || is_fetch(e.kind)) row["book"] = e.book;
  nlohmann::json result = nlohmann::json::parse(r.stdout_text, nullptr, false);
  if (r.timed_out) {
    row["failure"] = "timeout";
  } else if (r.signal != 0) {
    row["failure"] = fmt::format("crashed (signal {})", r.signal);
  } else if (result.is_discarded() || !result.is_object()) {
    const std::string tail =
        r.stderr_text.size() > 400 ? r.stderr_text.substr(r.stderr_text.size() - 400) : r.stderr_text;
    row["failure"] = fmt::format("no result (exit {}): {}", r.exit_code, tail);
  }
  row["result"] = result.is_object() ? result : nlohmann::json();
  row["success"] = !row.contains("failure");
  if (e.kind == "grasp" && result.is_object()) row["success"] = result.value("success", false);
  // a fetch succeeds when its verdict is right and, but for a search alone, it delivered the book
  if (is_fetch(e.kind) && result.is_object()) {
    row["success"] =
        result.value("verdict_right", false) &&
        (e.kind != "fetch" || !result.value("truth", nlohmann::json::object()).value("on_shelves", false) ||
         result.value("delivered_truly", false)) &&
        result.value("collisions", nlohmann::json::array()).empty();
  }
  return row;
}

// progress: a bar on a terminal, plain lines otherwise
class Progress {
 public:
  Progress(int total, int done) : total_(total), done_(done), start_(std::chrono::steady_clock::now()) {}
  void episode(bool success) {
    ++done_;
    ++ran_;
    successes_ += success ? 1 : 0;
    show(false);
  }
  void tick() { show(true); }
  void finish() const {
    if (tty_) std::cerr << "\n";
  }

 private:
  void show(bool tick) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double left = ran_ ? elapsed / ran_ * (total_ - done_) : 0.0;
    const std::string line =
        fmt::format("{}/{} episodes, {} succeeded, about {:.0f} s left", done_, total_, successes_, left);
    if (tty_) {
      const int width = 30, filled = total_ ? width * done_ / total_ : width;
      std::cerr << "\r[" << std::string(filled, '#') << std::string(width - filled, '.') << "] " << line << std::flush;
    } else if (!tick || elapsed - last_line_ >= 10.0) {
      std::cerr << "batch: " << line << std::endl;
      last_line_ = elapsed;
    }
  }

  int total_, done_, ran_ = 0, successes_ = 0;
  std::chrono::steady_clock::time_point start_;
  double last_line_ = 0.0;
  bool tty_ = ::isatty(STDERR_FILENO) != 0;
};

batch::Shard shard_of(const std::string& text) {
  if (!text.empty()) return batch::parse_shard(text);
  return batch::shard_from_environment([](const char* name) { return std::getenv(name); }).value_or(batch::Shard{});
}

// the episode sets of the command line: a suite file, or --scene, --episodes and --seed
std::vector<EpisodeSet> sets_of(const BatchOptions& o) {
  if (!o.suite.empty()) return load_suite(o.suite);
  if (o.episodes < 1) throw InputError("batch: give --suite FILE, or --episodes N (with --scene and --seed)");
  EpisodeSet set = o.set;
  check_kind(set.kind, "--kind");
  set.last_seed = set.first_seed + static_cast<std::uint64_t>(o.episodes) - 1;
  return {set};
}

BatchOutcome run_sets(const std::vector<EpisodeSet>& sets, const EpisodeRunSettings& s) {
  const batch::Shard shard = shard_of(s.shard);
  const std::vector<Episode> all = plan(sets);
  batch::ResultsFile results(s.out, s.resume);
  std::vector<Episode> todo;
  int done = 0;
  for (const Episode& e : all) {
    if (!shard.owns(e.index)) continue;
    if (results.contains(e.key())) {
      ++done;
    } else {
      todo.push_back(e);
    }
  }
  std::vector<batch::Command> commands;
  for (const Episode& e : todo) commands.push_back(command_of(e, s));
  std::signal(SIGINT, on_batch_signal);
  std::signal(SIGTERM, on_batch_signal);
  Progress progress(done + static_cast<int>(todo.size()), done);
  batch::run_processes(
      commands, s.jobs, s.timeout,
      [&](std::size_t i, const batch::ProcessResult& r) {
        nlohmann::json row = row_of(todo[i], static_cast<int>(all.size()), shard, r);
        if (!s.video.empty() && todo[i].kind == "grasp" && std::filesystem::exists(video_of(todo[i], s.video)))
          row["video"] = video_of(todo[i], s.video).string();
        results.append(row);
        progress.episode(row.value("success", false));
      },
      [&] { progress.tick(); }, &g_stop_batch);
  progress.finish();
  return {results.rows(), g_stop_batch.load()};
}

int run_batch(const BatchOptions& o) {
  const BatchOutcome outcome = run_sets(sets_of(o), {o.out, o.resume, o.jobs, o.timeout, o.gl, o.shard, o.video});
  std::cout << batch::summary_table(outcome.rows) << batch::fetch_table(outcome.rows);
  if (outcome.stopped) {
    std::cerr << "batch: stopped; --resume finishes it" << std::endl;
    return kRuntimeFailure;
  }
  return kSuccess;
}

}  // namespace

BatchOutcome run_suite(const std::filesystem::path& suite, const EpisodeRunSettings& settings) {
  return run_sets(load_suite(suite), settings);
}

std::function<int()> add_batch_command(CLI::App& app) {
  auto o = std::make_shared<BatchOptions>();
  auto seeds_start = std::make_shared<std::uint64_t>(1);
  CLI::App* command = app.add_subcommand(
      "batch",
      "Run many episodes without a screen, each in its own process (a crash or hang is that episode's failure), "
      "--jobs at a time, appending each finished one to a JSONL file (--out) that a kill leaves intact; --resume "
      "finishes it without running any episode twice. Prints a summary table.");
  command->add_option("--suite", o->suite, "A suite YAML: episodes: [{kind, scene, seeds: A..B, books, draw}]")
      ->check(CLI::ExistingFile);
  command->add_option("--scene", o->set.scene, "Without --suite: the scene file (default: the built-in scene)");
  command->add_option("--episodes", o->episodes, "Without --suite: how many episodes, one seed each")
      ->check(CLI::PositiveNumber);
  command->add_option("--seed", *seeds_start, "Without --suite: the first episode's seed (default 1)");
  command->add_option(
      "--kind", o->set.kind,
      "Without --suite: grasp (default), read (a reading view), track (a reading view and the 80 s tracking sweep) "
      "or fetch (a request drawn from --scene's catalog; docs/batches.md)");
  command->add_option("--jobs", o->jobs, "Episodes at a time (default 1)")->check(CLI::Range(1, 64));
  command->add_option("--out", o->out, "The results file (JSONL)")->required();
  command->add_flag("--resume", o->resume, "Finish an interrupted --out, running only the episodes it lacks");
  command->add_option("--timeout", o->timeout, "s of wall time an episode may take before it is killed (default 900)")
      ->check(CLI::NonNegativeNumber);
  command->add_option("--shard", o->shard,
                      "K/N: run only the K-th of N disjoint slices (default: SLURM_ARRAY_TASK_ID and _COUNT, or "
                      "JOB_COMPLETION_INDEX with LIBRARIAN_SHARD_COUNT, else all)");
  command->add_option("--gl", o->gl, "GL backend of the episodes (osmesa or egl)");
  command->add_option("--video", o->video,
                      "Record each grasp episode's video (as `grasp --video`) into this folder: "
                      "episode_<index>_seed_<seed>.mp4, named in its row");
  return [o, seeds_start] {
    o->set.first_seed = *seeds_start;
    return run_batch(*o);
  };
}

std::function<int()> add_merge_command(CLI::App& app) {
  auto files = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  CLI::App* command = app.add_subcommand(
      "merge",
      "Join the results files of one batch's shards: checks that no episode is missing or there twice, writes them in "
      "episode order (--out) and prints the summary table.");
  command->add_option("files", *files, "Results files (JSONL) of the shards")->required()->check(CLI::ExistingFile);
  command->add_option("--out", *out, "Write the joined results here (JSONL)");
  return [files, out] {
    std::map<int, nlohmann::json> by_index;
    std::map<int, std::string> from;
    int total = -1;
    for (const std::string& file : *files) {
      for (nlohmann::json& row : batch::read_results(file)) {
        const int index = row.value("index", -1);
        const int episodes = row.value("episodes", -1);
        if (total < 0) total = episodes;
        if (index < 0 || episodes != total)
          throw InputError(file + ": episode " + row["key"].get<std::string>() + " is not of the same batch");
        if (by_index.count(index))
          throw InputError(fmt::format("episode {} ({}) is in {} and in {}", index, row["key"].get<std::string>(),
                                       from[index], file));
        from[index] = file;
        by_index[index] = std::move(row);
      }
    }
    std::vector<int> missing;
    for (int i = 0; i < total; ++i)
      if (!by_index.count(i)) missing.push_back(i);
    if (!missing.empty())
      throw InputError(fmt::format("{} of {} episodes missing (first: {})", missing.size(), total, missing.front()));
    std::vector<nlohmann::json> rows;
    std::string text;
    for (auto& [index, row] : by_index) {
      text += row.dump() + "\n";
      rows.push_back(row);
    }
    if (!out->empty()) write_file_atomically(*out, text);
    std::cout << batch::summary_table(rows) << batch::fetch_table(rows);
    return static_cast<int>(kSuccess);
  };
}

}  // namespace librarian::app
