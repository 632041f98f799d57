#pragma once
/// @file
/// `librarian batch` and `librarian merge`: many episodes without a screen, each in its own
/// process, their results appended to a JSONL file that survives a kill; and the joining of
/// the shards of one batch run on several machines.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

namespace librarian::app {

/// How a batch runs its episodes.
struct EpisodeRunSettings {
  std::filesystem::path out;  ///< the results file (JSONL)
  bool resume = false;        ///< finish `out`, running only the episodes it lacks; else `out` must not exist
  int jobs = 1;               ///< episodes at a time, in [1, 64]
  double timeout = 900.0;     ///< s of wall time an episode may take before it is killed; 0: none
  std::string gl;             ///< the episodes' GL backend (osmesa, egl); empty: their default
  std::string shard;          ///< "K/N": one slice; empty: the scheduler's (Slurm, Kubernetes), else all
  std::string video{};        ///< a folder for each grasp episode's video; empty: none
};

/// What a batch ended with.
struct BatchOutcome {
  std::vector<nlohmann::json> rows;  ///< the results file's rows, those of earlier runs included
  bool stopped = false;              ///< SIGINT or SIGTERM stopped it before every episode ran
};

/// Runs the episodes of a suite file (`librarian batch --suite`) with a progress display on
/// stderr. @throws InputError naming the suite's file and line of a bad key or value.
BatchOutcome run_suite(const std::filesystem::path& suite, const EpisodeRunSettings& settings);

std::function<int()> add_batch_command(CLI::App& app);
std::function<int()> add_merge_command(CLI::App& app);

}  // namespace librarian::app
