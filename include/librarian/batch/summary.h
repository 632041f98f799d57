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

/// The fetch episodes (kinds fetch, search, naive-search) of one kind, by what the ground truth
/// says of the requested book.
struct FetchFigures {
  std::string kind;
  int in_place = 0, in_place_right = 0;    ///< on the shelves where the order puts it; found there
  int misplaced = 0, misplaced_right = 0;  ///< out of its place; found where it stands
  int missing = 0, missing_right = 0;      ///< catalogued, not on the shelves; called absent
  /// its place (where it stands, or would) out of the camera's sight; refused as out of reach
  /// (these are not counted in the three above)
  int out_of_sight = 0, out_of_sight_right = 0;
  int stale = 0, stale_right = 0;  ///< of all three, those a stale first code sends astray
  int found = 0, delivered = 0;    ///< found right; of those, truly delivered (kind fetch)
  int wrong_books = 0;             ///< a book held at the end that is not the requested one
  int with_collisions = 0;         ///< episodes where the robot touched furniture or a book
  int no_result = 0;               ///< rows without a result (crash, timeout)
  std::vector<double> search_s;    ///< s, simulated, the search phase of each episode
  std::vector<double> views;       ///< views of each episode
};

/// The fetch rows' figures, a kind each, in kind order.
std::vector<FetchFigures> fetch_figures(const std::vector<nlohmann::json>& rows);

/// A Markdown table of fetch_figures, or "" when no row is a fetch.
std::string fetch_table(const std::vector<nlohmann::json>& rows);

}  // namespace librarian::batch
