#include "librarian/tasks/fetch_task.h"

#include <fmt/format.h>

#include "librarian/common/error.h"
#include "librarian/lcc/call_number.h"
#include "librarian/search/occupancy_grid.h"
#include "librarian/tasks/base_motion.h"

namespace librarian::tasks {

nlohmann::json to_json(const FetchResult& r) {
  nlohmann::json phases = nlohmann::json::object();
  double total = 0.0;
  for (const FetchPhase& p : r.phases) {
    phases[p.name] = p.seconds;
    total += p.seconds;
  }
  return {{"call_number", r.call_number},
          {"title", r.title},
          {"found", r.found},
          {"verdict", r.verdict},
          {"reason", r.reason},
          {"search", search::to_json(r.search)},
          {"grasp", r.grasp ? to_json(*r.grasp) : nlohmann::json(nullptr)},
          {"delivered", r.delivered},
          {"returned", r.returned},
          {"time_s", phases},
          {"total_time_s", total},
          {"base_path_m", r.base_path_m},
          {"camera_moves", r.looks.camera_moves},
          {"views", r.looks.views},
          {"labels_read", r.search.labels_read},
          {"ocr_calls", r.looks.ocr_calls},
          {"replans", r.replans},
          {"notes", r.looks.notes}};
}

library::CatalogEntry resolve_request(const library::LibraryDatabase& database, const std::optional<std::string>& title,
                                      const std::optional<std::string>& call_number) {
  if (title.has_value() == call_number.has_value()) {
    throw InputError("a request names its book either by title or by call number, one of the two");
  }
  if (title) {
    const std::vector<library::CatalogEntry> entries = database.find_title(*title);
    if (entries.empty()) throw InputError(fmt::format("no book titled '{}' in the catalog", *title));
    return entries.front();
  }
  const lcc::CallNumber number = lcc::parse_or_throw(*call_number);
  const std::optional<library::CatalogEntry> entry = database.find_call_number(number);
  if (!entry) throw InputError(fmt::format("'{}' is not in the catalog", number.canonical()));
  return *entry;
}

namespace {

struct Located {
  const library::Floor* floor = nullptr;
  const library::Bookcase* bookcase = nullptr;
};

// the bookcase the database puts the book in (the first one, before every first code), and its floor
Located locate(const library::LibraryDescription& library, const library::LibraryDatabase& database,
               const std::string& call_number) {
  const std::optional<library::BookcaseLocation> at = database.locate(lcc::parse_or_throw(call_number));
  const auto placed = library.bookcases();
  if (placed.empty()) throw InputError(library.source + ": the library has no bookcases");
  for (const auto& p : placed) {
    if (!at || p.bookcase->id == at->bookcase) return {p.floor, p.bookcase};
  }
  throw InputError(fmt::format("{}: the database's bookcase '{}' is not in the library", library.source, at->bookcase));
}

// one episode, its legs as member functions
class Episode {
 public:
  Episode(hal::Robot& robot, const kinematics::ArmModel& arm, const library::LibraryDescription& library,
          library::LibraryDatabase& database, const Catalog& catalog, const library::CatalogEntry& book,
          vision::OcrEngine& engine, const FetchTaskOptions& options, const FetchObservers& observers)
      : robot_(robot),
        arm_(arm),
        library_(library),
        database_(database),
        catalog_(catalog),
        book_(book),
        engine_(engine),
        options_(options),
        observer_(observers.grasp),
        located_(locate(library, database, book.call_number)),
        grid_(search::OccupancyGrid::from_floor(*located_.floor, options.grid_resolution)),
        navigator_(grid_, dock(), robot.base->odometry().pose, options.navigation),
        mover_(navigator_),
        viewer_(robot, arm, library, catalog, engine, mover_, options.viewer) {
    viewer_.set_observer(observers.views);
    result_.call_number = book.call_number;
    result_.title = book.title;
  }

  FetchResult run() {
    if (!options_.search_only) check_delivery();
    bool arrived = false;
    leg("navigate", [&] { arrived = go_to_bookcase(); });
    if (arrived) {
      leg("search", [&] { search(); });
    } else {
      result_.verdict = "refused";  // the reason says where the drive stopped
    }
    if (result_.found && !options_.search_only) leg("grasp", [&] { grasp(); });
    if (result_.grasp && result_.grasp->success) leg("deliver", [&] { deliver(); });
    if (!options_.search_only) leg("return", [&] { result_.returned = drive_to(dock(), "the dock"); });
    result_.looks = viewer_.costs();
    result_.replans = navigator_.replans();
    return result_;
  }

 private:
  hal::Pose2d dock() const {
    if (!located_.floor->dock) {
      throw InputError(fmt::format("{}: floor '{}' has no dock for the robot", library_.source, located_.floor->id));
    }
    const library::MapPose& d = *located_.floor->dock;
    return {d.x, d.y, d.yaw};
  }
  void check_delivery() const {
    if (!located_.floor->delivery) {
      throw InputError(
          fmt::format("{}: floor '{}' has no delivery point for the book", library_.source, located_.floor->id));
    }
  }
  template <typename Leg>
  void leg(const char* name, Leg body) {
    const double start = robot_.clock->now().count();
    body();
    result_.phases.push_back({name, robot_.clock->now().count() - start});
  }

  bool drive_to(const hal::Pose2d& goal, const std::string& what) {
    // the arm folded over the base first, clear of the bookcase: the planner keeps the base's
    // disc clear, not an arm held out
    if (!viewer_.step_back_and_fold()) {
      result_.reason = fmt::format("the arm did not fold to drive to {}: {}", what, viewer_.costs().notes.back());
      return false;
    }
    const BaseMoveResult moved = mover_.move_to(robot_, goal);
    result_.base_path_m += moved.travelled;
    if (!moved.ok) result_.reason = fmt::format("the base did not get to {}: {}", what, moved.why);
    return moved.ok;
  }

  bool go_to_bookcase() {
    return drive_to(search::stand_before_module(*located_.bookcase, 0, 1.25), "bookcase " + located_.bookcase->id);
  }

  void search() {
    const double travelled_before = viewer_.costs().base_travel;
    const lcc::CallNumber target = lcc::parse_or_throw(book_.call_number);
    result_.search = options_.naive_search ? search::naive_search(library_, database_, target, viewer_, options_.search)
                                           : search::search_book(library_, database_, target, viewer_, options_.search);
    result_.base_path_m += viewer_.costs().base_travel - travelled_before;
    const search::SearchVerdict verdict = result_.search.verdict;
    result_.found = verdict == search::SearchVerdict::found || verdict == search::SearchVerdict::misplaced_found;
    result_.verdict = search::to_string(verdict);
    if (result_.found) {
      result_.reason = fmt::format("read on {}", search::to_string(*result_.search.place));
    } else if (verdict == search::SearchVerdict::out_of_reach) {
      result_.verdict = "refused";
      result_.reason = fmt::format("out of reach: it would stand on {}, which the camera cannot see",
                                   search::to_string(*result_.search.predicted));
    } else {
      result_.reason = "not where the shelf order puts it, nor around it";
    }
  }

  void grasp() {
    if (viewer_.read_from_above(*result_.search.place)) {
      result_.verdict = "refused";
      result_.reason = fmt::format(
          "out of reach: {} is read from above, and the grasp's approach there would bring the nails into "
          "the board under the book",
          search::to_string(*result_.search.place));
      return;
    }
    // the grasp starts from a view of the label, centred, at the reading distance
    if (!viewer_.stand_before(*result_.search.place, result_.search.label.position)) {
      result_.reason = "the base did not get to the grasp's stand: " + viewer_.costs().notes.back();
      return;
    }
    result_.grasp = run_grasp_task(robot_, arm_, catalog_, book_.call_number, engine_, options_.grasp, observer_);
    if (result_.grasp->refused) {
      result_.verdict = "refused";
      result_.reason = result_.grasp->reason;
    } else if (!result_.grasp->success) {
      result_.reason = "the grasp failed: " + result_.grasp->reason;
    }
  }

  void deliver() {
    // back from the shelf with the book, folded, then to the delivery point
    const library::MapPose& d = *located_.floor->delivery;
    result_.delivered = drive_to({d.x, d.y, d.yaw}, "the delivery point");
    if (result_.delivered) result_.reason = "delivered";
  }

  hal::Robot& robot_;
  const kinematics::ArmModel& arm_;
  const library::LibraryDescription& library_;
  library::LibraryDatabase& database_;
  const Catalog& catalog_;
  const library::CatalogEntry& book_;
  vision::OcrEngine& engine_;
  const FetchTaskOptions& options_;
  GraspTaskObserver* observer_;
  Located located_;
  search::OccupancyGrid grid_;
  search::Navigator navigator_;
  NavigatingMover mover_;
  RobotShelfViewer viewer_;
  FetchResult result_;
};

}  // namespace

FetchResult run_fetch_task(hal::Robot& robot, const kinematics::ArmModel& arm,
                           const library::LibraryDescription& library, library::LibraryDatabase& database,
                           const Catalog& catalog, const library::CatalogEntry& book, vision::OcrEngine& engine,
                           const FetchTaskOptions& options, const FetchObservers& observers) {
  Episode episode(robot, arm, library, database, catalog, book, engine, options, observers);
  return episode.run();
}

}  // namespace librarian::tasks
