#pragma once
/// @file
/// Which slice of a batch this process runs: the K-th of N disjoint slices, from the command
/// line or from the scheduler that started it (Slurm job arrays, Kubernetes Indexed Jobs).

#include <functional>
#include <optional>
#include <string>

namespace librarian::batch {

/// The slice `index` (0-based) of `count`: the episodes whose index modulo `count` is `index`.
struct Shard {
  int index = 0;
  int count = 1;
  bool owns(int episode) const { return episode % count == index; }
  std::string text() const { return std::to_string(index) + "/" + std::to_string(count); }
};

/// "K/N" with 0 <= K < N. @throws InputError naming the text.
Shard parse_shard(const std::string& text);

/// The shard a scheduler gave this process, from its environment (`getenv`): Slurm's
/// SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_MIN (default 0) and SLURM_ARRAY_TASK_COUNT, or
/// Kubernetes' JOB_COMPLETION_INDEX with LIBRARIAN_SHARD_COUNT (which the Indexed Job's
/// manifest sets to its completions). nullopt when neither is set. @throws InputError for
/// values that are not a shard, naming the variables.
std::optional<Shard> shard_from_environment(const std::function<const char*(const char*)>& getenv);

}  // namespace librarian::batch
