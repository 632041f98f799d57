#pragma once
/// @file
/// The fetch's referee, on the simulator's side: it builds the library's database as a
/// librarian would (the catalog, and each bookcase's first call number entered by hand), asks
/// the simulator to free the books around the requested one, runs the episode, and scores
/// the verdict against the generator's ground truth.

#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "librarian/evaluation/fetch_film.h"
#include "librarian/evaluation/grasp_benchmark.h"
#include "librarian/evaluation/simulation_cost.h"
#include "librarian/library/library_database.h"
#include "librarian/scene/procedural_library.h"
#include "librarian/tasks/fetch_task.h"

namespace librarian::evaluation {

struct RefereedFetchOptions {
  std::optional<std::filesystem::path> scene;  ///< nullopt: scenes/library.yaml's text is not built in: required
  std::uint64_t seed = 1;
  std::optional<std::string> title;        ///< the request, by title
  std::optional<std::string> call_number;  ///< or by call number
  std::string engine = "tesseract";
  /// The library database the episode reads and updates; created from the scene when the
  /// file does not exist. nullopt: a fresh one for this episode alone.
  std::optional<std::filesystem::path> database;
  /// Bookcases (never the first) whose first call number a new database has stale, as after
  /// books were shifted along the shelves and nobody updated it (create_library_database).
  /// In [0, 20]; more than the library's bookcases but the first means all of those.
  int stale_bookcases = 0;
  tasks::FetchTaskOptions task;
};

/// A stale first call number: bookcase `bookcase`'s entry in the database is `entered`, while
/// the shelves begin with `truth`.
struct StaleEntry {
  std::string bookcase;
  std::string entered;
  std::string truth;
};

/// Where the ground truth has the requested book.
struct FetchTruth {
  bool on_shelves = false;  ///< false: catalogued, missing from the shelves
  bool misplaced = false;   ///< the generator put it out of its place
  std::string bookcase;
  int module = 0;
  int shelf = 0;
  double position = 0.0;  ///< m, its centre from the module's left inner side
  /// The database's catalog has it in another bookcase than the true first codes would, by a
  /// stale first code.
  bool home_stale = false;
  /// Its shelf's labels are high enough for the robot's camera (the viewer's
  /// min_label_height); a book out of sight is refused as out of reach.
  bool in_sight = true;
};

/// A collision the referee saw: the robot touched furniture (a bookcase, a wall, a table) at
/// any time, or a book outside the grasp.
struct Collision {
  double time = 0.0;  ///< s, the simulation's clock
  std::string robot;  ///< the robot's geom
  std::string other;
};

/// One refereed fetch.
struct FetchReport {
  tasks::FetchResult episode;
  FetchTruth truth;
  /// The verdict agrees with the truth: a book on the shelves found where it stands (found,
  /// or misplaced-found for one out of place), one missing called absent, and one whose place
  /// is out of sight refused as out of reach with that bookcase and module predicted.
  bool verdict_right = false;
  /// The episode says it delivered the book, and the requested book is in the robot's hold
  /// when the episode ends (it was carried to the delivery point and back).
  bool delivered = false;
  /// The book the robot holds at the end (a book its geoms touch) is not the one requested.
  bool wrong_book = false;
  std::vector<Collision> collisions;
  /// The database's stale first codes (those of a database the episode created).
  std::vector<StaleEntry> stale;
  SimulationCost simulation;
};

nlohmann::json to_json(const FetchReport& report);

/// The first call numbers of `stale_bookcases` bookcases (drawn from the seed's stream, never
/// the first bookcase) as a librarian entered them before books were shifted: the true first
/// code moved 2 to 12 books earlier or later in shelf order, still between the neighbours'
/// first codes. Empty for 0. @throws InputError for a count out of [0, 20].
std::vector<StaleEntry> stale_first_call_numbers(const scene::GeneratedLibrary& generated, int stale_bookcases,
                                                 std::uint64_t seed);

/// The library database of a generated library: `description`'s bookcases with each one's
/// first call number (what a librarian enters by hand: the true one, or the entry of `stale`
/// for its bookcase), and the catalog, each book's home bookcase the one its call number falls
/// in by those first codes. @throws InputError as LibraryDatabase.
library::LibraryDatabase create_library_database(const std::filesystem::path& path,
                                                 const library::LibraryDescription& description,
                                                 const scene::GeneratedLibrary& generated,
                                                 const std::vector<StaleEntry>& stale = {});

/// `count` requests of a scene's seed, as readers make them: call numbers drawn uniformly
/// from its catalog (books on every shelf, out of place or missing from the shelves alike),
/// without repeats, from the seed's own stream. With stale bookcases (as the referee makes
/// them for the seed), up to 2 requests of each stale entry are books its stale code sends to
/// the wrong bookcase. @throws InputError for a scene without a library, a count out of
/// [1, 200] or stale bookcases out of [0, 20].
std::vector<std::string> fetch_requests(const std::optional<std::filesystem::path>& scene, std::uint64_t seed,
                                        int count, int stale_bookcases = 0);

/// Runs and scores one fetch; with a `film` sink, films it (FetchFilm, a frame each
/// `film_period` s). @throws InputError for a bad scene, a scene without a library, a request
/// the catalog does not hold (or that names no book, or two), or a robot that is not
/// simulated.
FetchReport run_refereed_fetch(const RobotMaker& make_robot, const RefereedFetchOptions& options,
                               const tasks::FetchObservers& observers = {}, const FetchFilm::FrameSink& film = {},
                               double film_period = 0.2);

}  // namespace librarian::evaluation
