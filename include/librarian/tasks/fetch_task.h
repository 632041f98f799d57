#pragma once
/// @file
/// The whole episode of paper 001, written once against the robot's interfaces: a requested
/// book looked up in the catalog, the base driven to the bookcase the library database puts
/// it in, the bookcase search, the grasp, the book carried to the delivery point, and the
/// robot back at its dock. It sees the cameras, the wrist sensor, the joints, the odometry,
/// the laser, the library map, the catalog and the database, nothing else.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "librarian/hal/robot.h"
#include "librarian/kinematics/arm_model.h"
#include "librarian/library/library_database.h"
#include "librarian/library/library_description.h"
#include "librarian/search/bookcase_search.h"
#include "librarian/search/navigator.h"
#include "librarian/tasks/catalog.h"
#include "librarian/tasks/grasp_task.h"
#include "librarian/tasks/robot_shelf_viewer.h"
#include "librarian/vision/ocr_engine.h"

namespace librarian::tasks {

struct FetchTaskOptions {
  search::SearchOptions search;
  RobotShelfViewerOptions viewer;
  GraspTaskOptions grasp = default_grasp_task_options();
  search::NavigationOptions navigation;
  /// m a cell of the map's grid the base plans and localizes on, in [0.01, 0.2].
  double grid_resolution = 0.025;
  /// Runs the search only: nothing is grasped or carried (the search benchmark's episodes).
  bool search_only = false;
  /// Searches with the naive baseline (every shelf of the predicted bookcase, left to right)
  /// instead of paper 001's search; it records nothing in the database.
  bool naive_search = false;
};

/// The time an episode's phase took on the robot's clock.
struct FetchPhase {
  std::string name;  ///< navigate, search, grasp, deliver, return
  double seconds = 0.0;
};

/// The episode as the robot knows it.
struct FetchResult {
  std::string call_number;  ///< canonical, as the catalog has it
  std::string title;
  bool found = false;  ///< the search read the book's label on a shelf
  /// found, misplaced-found, absent, or refused: the grasp refused it, the shelf is out of the
  /// camera's reach, or the base did not get to the bookcase (the search did not run)
  std::string verdict = "absent";
  std::string reason;  ///< for people
  search::SearchResult search;
  std::optional<GraspTaskResult> grasp;
  bool delivered = false;  ///< the base reached the delivery point with the book held
  bool returned = false;   ///< the base is back at its dock
  std::vector<FetchPhase> phases;
  double base_path_m = 0.0;  ///< by the odometry, every leg
  ViewerCosts looks;         ///< the search's (and the grasp's start's) views
  int replans = 0;           ///< paths planned anew around something in the way
};

/// The result as JSON: the verdict, the search's result, the grasp's (to_json) under "grasp"
/// with its "success", the time by phase, the base's path, camera moves, labels read and
/// OCR calls.
nlohmann::json to_json(const FetchResult& result);

/// The call number a request names: `title` looked up in the database's catalog (the first
/// of its volumes in shelf order when several share it), else `call_number`'s canonical form
/// when the catalog holds it. @throws InputError naming the request when neither or both are
/// given, the title or number is not in the catalog, or the number does not parse.
library::CatalogEntry resolve_request(const library::LibraryDatabase& database, const std::optional<std::string>& title,
                                      const std::optional<std::string>& call_number);

/// Who watches the episode: the grasp's observer, and one that sees every image the search's
/// views grab (RobotShelfViewer::set_observer). Either may be null.
struct FetchObservers {
  GraspTaskObserver* grasp = nullptr;
  ShelfReadingObserver* views = nullptr;
};

/// The episode. The robot is started and stands at its floor's dock (the library map's
/// `dock`); `catalog` is the library's, the database its representation (read and updated).
/// Failures of the robot's legs come back in the result; @throws InputError for a library
/// without a dock or delivery point on the book's floor, RuntimeError for a device failure
/// outside a leg.
FetchResult run_fetch_task(hal::Robot& robot, const kinematics::ArmModel& arm,
                           const library::LibraryDescription& library, library::LibraryDatabase& database,
                           const Catalog& catalog, const library::CatalogEntry& book, vision::OcrEngine& engine,
                           const FetchTaskOptions& options = {}, const FetchObservers& observers = {});

}  // namespace librarian::tasks
