#pragma once
/// @file
/// What a batch's rows add up to: episodes, successes and failures by kind and scene.

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace librarian::batch {

/// The episodes of one kind in one scene.
struct EpisodeGroup {
  std::string kind;   ///< grasp, read, ...
  std::string scene;  ///< the scene file as the row names it ("default": the built-in scene)
  int episodes = 0;
  int successes = 0;
  std::vector<double> success_times_s;  ///< s, simulated: the result's time_s of each success that has one
  std::map<std::string, int> failures;  ///< episodes by failure code (the row's, else its result's)
};

/// Why a row's episode failed: its own `failure` (timeout, crash; cut to 24 characters), else
/// its result's `failure` code; empty for a success.
std::string failure_of(const nlohmann::json& row);

/// The rows grouped by kind and scene, in that order.
std::vector<EpisodeGroup> group_by_kind_and_scene(const std::vector<nlohmann::json>& rows);

/// A Markdown table of the groups: episodes, successes and their rate, the mean time of the
/// successes and the failures by code.
std::string summary_table(const std::vector<nlohmann::json>& rows);

}  // namespace librarian::batch
