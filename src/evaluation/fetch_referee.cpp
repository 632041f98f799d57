#include "librarian/evaluation/fetch_referee.h"

#include <unistd.h>

#include <algorithm>
#include <random>
#include <unordered_set>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "librarian/common/error.h"
#include "librarian/common/seed_streams.h"
#include "librarian/evaluation/grasp_referee.h"
#include "librarian/kinematics/librarian_arm.h"
#include "librarian/lcc/call_number.h"
#include "librarian/lcc/shelf_order.h"
#include "librarian/scene/scene_description.h"
#include "librarian/search/occupancy_grid.h"
#include "librarian/sim/sim_backend.h"
#include "librarian/tasks/robot_session.h"

namespace librarian::evaluation {

nlohmann::json to_json(const FetchReport& report) {
  nlohmann::json json = tasks::to_json(report.episode);
  json["truth"] = {{"on_shelves", report.truth.on_shelves}, {"misplaced", report.truth.misplaced},
                   {"bookcase", report.truth.bookcase},     {"module", report.truth.module},
                   {"shelf", report.truth.shelf},           {"position", report.truth.position},
                   {"home_stale", report.truth.home_stale}, {"in_sight", report.truth.in_sight}};
  json["verdict_right"] = report.verdict_right;
  json["delivered_truly"] = report.delivered;
  json["wrong_book"] = report.wrong_book;
  nlohmann::json collisions = nlohmann::json::array();
  for (const Collision& c : report.collisions) {
    collisions.push_back({{"time_s", c.time}, {"robot", c.robot}, {"other", c.other}});
  }
  json["collisions"] = collisions;
  nlohmann::json stale = nlohmann::json::array();
  for (const StaleEntry& s : report.stale) {
    stale.push_back({{"bookcase", s.bookcase}, {"entered", s.entered}, {"truth", s.truth}});
  }
  json["stale_first_codes"] = stale;
  json["simulation"] = to_json(report.simulation);
  return json;
}

std::vector<StaleEntry> stale_first_call_numbers(const scene::GeneratedLibrary& generated, int stale_bookcases,
                                                 std::uint64_t seed) {
  if (stale_bookcases < 0 || stale_bookcases > 20) throw InputError("stale bookcases: the count must be in [0, 20]");
  std::vector<std::string> codes;
  for (const scene::GeneratedBook& book : generated.books) codes.push_back(book.call_number);
  codes = lcc::in_shelf_order(codes);
  const auto index_of = [&](const std::string& code) {
    return static_cast<int>(std::lower_bound(codes.begin(), codes.end(), code,
                                             [](const std::string& a, const std::string& b) {
                                               return lcc::compare(lcc::parse_or_throw(a), lcc::parse_or_throw(b)) < 0;
                                             }) -
                            codes.begin());
  };
  const auto& firsts = generated.first_call_numbers;
  std::vector<std::size_t> candidates;  // every bookcase but the first
  for (std::size_t i = 1; i < firsts.size(); ++i) candidates.push_back(i);
  std::mt19937_64 random(stream_seed(seed, streams::kFetchStale));
  std::shuffle(candidates.begin(), candidates.end(), random);
  candidates.resize(std::min(candidates.size(), static_cast<std::size_t>(stale_bookcases)));
  std::sort(candidates.begin(), candidates.end());
  std::vector<StaleEntry> stale;
  for (const std::size_t i : candidates) {
    const int truth = index_of(firsts[i].second);
    const int low = index_of(firsts[i - 1].second) + 1;
    const int high = i + 1 < firsts.size() ? index_of(firsts[i + 1].second) - 1 : static_cast<int>(codes.size()) - 1;
    const int shift = std::uniform_int_distribution<int>(2, 12)(random);
    const bool earlier = std::uniform_int_distribution<int>(0, 1)(random) == 0;
    const int entered = std::clamp(earlier ? truth - shift : truth + shift, low, high);
    if (entered != truth) stale.push_back({firsts[i].first, codes[entered], firsts[i].second});
  }
  return stale;
}

library::LibraryDatabase create_library_database(const std::filesystem::path& path,
                                                 const library::LibraryDescription& description,
                                                 const scene::GeneratedLibrary& generated,
                                                 const std::vector<StaleEntry>& stale) {
  library::LibraryDatabase database = library::LibraryDatabase::create(path, description);
  for (const auto& [bookcase, first] : generated.first_call_numbers) {
    std::string entered = first;
    for (const StaleEntry& s : stale) {
      if (s.bookcase == bookcase) entered = s.entered;
    }
    database.set_first_call_number(bookcase, lcc::parse_or_throw(entered));
  }
  std::vector<library::CatalogEntry> entries;
  for (const scene::GeneratedBook& book : generated.books) {
    const std::optional<library::BookcaseLocation> home = database.locate(lcc::parse_or_throw(book.call_number));
    entries.push_back({book.title, book.author, book.call_number, home ? home->bookcase : book.bookcase});
  }
  database.add_to_catalog(entries);
  return database;
}

namespace {

FetchTruth truth_of(const scene::GeneratedLibrary& library, const library::LibraryDescription& description,
                    const std::string& call_number) {
  for (const scene::GeneratedBook& book : library.books) {
    if (book.call_number != call_number) continue;
    FetchTruth truth{!book.flags.missing, book.flags.misplaced, book.bookcase, book.module, book.shelf, 0.0};
    for (const auto& placed : description.bookcases()) {
      const library::Bookcase& b = *placed.bookcase;
      if (b.id != book.bookcase) continue;
      truth.position = search::in_bookcase(b, {book.position[0], book.position[1]}).x - b.module_left(book.module);
    }
    return truth;
  }
  throw InputError(fmt::format("'{}' is in the catalog but not in the generated library", call_number));
}

// the book in the gripper at the end, if any: a book the robot's geoms touch then
const scene::GeneratedBook* book_in_gripper(const sim::RobotWorld& world, const scene::GeneratedLibrary& library) {
  for (const auto& [robot, other] : world.robot_contacts()) {
    if (other.rfind("book_", 0) != 0) continue;
    for (const scene::GeneratedBook& b : library.books) {
      if (other == "book_" + std::to_string(b.id)) return &b;
    }
  }
  return nullptr;
}

// contacts of the robot with furniture at any time, with books outside the grasp (the
// target's own, once the grasp has it, are the carrying)
std::vector<Collision> collisions_of(const std::vector<sim::RobotWorld::ContactEvent>& events,
                                     const tasks::FetchResult& episode, double start, const std::string& target_geom) {
  double grasp_from = -1.0, grasp_to = -1.0, t = start;
  for (const tasks::FetchPhase& phase : episode.phases) {
    if (phase.name == "grasp") grasp_from = t, grasp_to = t + phase.seconds;
    t += phase.seconds;
  }
  std::vector<Collision> collisions;
  for (const sim::RobotWorld::ContactEvent& e : events) {
    const bool book = e.other.rfind("book_", 0) == 0 || e.other.rfind("label_", 0) == 0;
    const bool in_grasp = e.time >= grasp_from && e.time <= grasp_to;
    const bool held = grasp_from >= 0.0 && e.time >= grasp_from && e.other == target_geom;
    if (!book || (!in_grasp && !held)) collisions.push_back({e.time, e.robot, e.other});
  }
  return collisions;
}

// whether the robot's camera sees the labels of the truth's shelf
bool in_sight(const library::LibraryDescription& library, const FetchTruth& truth,
              const tasks::RobotShelfViewerOptions& viewer) {
  for (const auto& placed : library.bookcases()) {
    if (placed.bookcase->id != truth.bookcase) continue;
    return tasks::labels_in_sight(kinematics::librarian_arm_model(),
                                  placed.bookcase->shelf_top(truth.shelf) + viewer.label_above_board, viewer);
  }
  return true;
}

// the bookcase the true first codes put a call number in (the first, before every one)
std::string true_home(const scene::GeneratedLibrary& library, const std::string& call_number) {
  const lcc::CallNumber number = lcc::parse_or_throw(call_number);
  std::string home = library.first_call_numbers.empty() ? "" : library.first_call_numbers.front().first;
  for (const auto& [bookcase, first] : library.first_call_numbers) {
    if (lcc::compare(lcc::parse_or_throw(first), number) <= 0) home = bookcase;
  }
  return home;
}

bool verdict_right(const tasks::FetchResult& episode, const FetchTruth& truth) {
  if (!truth.in_sight) {
    const std::optional<search::ShelfPlace>& p = episode.search.predicted;
    return episode.search.verdict == search::SearchVerdict::out_of_reach && p && p->bookcase == truth.bookcase &&
           p->module == truth.module;
  }
  if (!truth.on_shelves) return episode.verdict == "absent";
  if (!episode.search.place) return false;
  const search::ShelfPlace& p = *episode.search.place;
  return p.bookcase == truth.bookcase && p.module == truth.module && p.shelf == truth.shelf;
}

}  // namespace

std::vector<std::string> fetch_requests(const std::optional<std::filesystem::path>& scene_file, std::uint64_t seed,
                                        int count, int stale_bookcases) {
  if (count < 1 || count > 200) throw InputError("fetch requests: the count must be in [1, 200]");
  const scene::SceneDescription scene = scene::load_scene_or_default(scene_file);
  if (!scene.library) throw InputError(scene.source + ": fetch requests need a scene with a library");
  const scene::World world = scene::build_world(scene, seed);
  std::vector<std::string> codes;
  for (const scene::GeneratedBook& book : world.library.books) codes.push_back(book.call_number);
  std::mt19937_64 random(stream_seed(seed, streams::kFetchRequests));
  std::shuffle(codes.begin(), codes.end(), random);
  // books the stale entries send astray first: those between an entry and the truth
  std::vector<lcc::CallNumber> numbers;
  for (const std::string& code : codes) numbers.push_back(lcc::parse_or_throw(code));
  std::vector<std::string> requests;
  std::unordered_set<std::string> taken_codes;
  for (const StaleEntry& s : stale_first_call_numbers(world.library, stale_bookcases, seed)) {
    const lcc::CallNumber entered = lcc::parse_or_throw(s.entered), truth = lcc::parse_or_throw(s.truth);
    const bool earlier = lcc::compare(entered, truth) < 0;
    const lcc::CallNumber& low = earlier ? entered : truth;
    const lcc::CallNumber& high = earlier ? truth : entered;
    int taken = 0;
    for (std::size_t i = 0; i < codes.size() && taken < 2; ++i) {
      const bool astray = lcc::compare(numbers[i], low) >= 0 && lcc::compare(numbers[i], high) < 0;
      if (astray && taken_codes.insert(codes[i]).second) {
        requests.push_back(codes[i]);
        ++taken;
      }
    }
  }
  for (const std::string& code : codes) {
    if (taken_codes.insert(code).second) requests.push_back(code);
  }
  requests.resize(std::min(requests.size(), static_cast<std::size_t>(count)));
  return requests;
}

FetchReport run_refereed_fetch(const RobotMaker& make_robot, const RefereedFetchOptions& options,
                               const tasks::FetchObservers& observers, const FetchFilm::FrameSink& film,
                               double film_period) {
  const scene::SceneDescription scene = scene::load_scene_or_default(options.scene);
  if (!scene.library) throw InputError(scene.source + ": a fetch needs a scene with a library (the `library` key)");
  const scene::World generated = scene::build_world(scene, options.seed);
  const tasks::Catalog catalog = library_catalog(generated.library);
  // the library's database: the one given, or a fresh one for this episode
  std::optional<std::filesystem::path> scratch;
  std::filesystem::path path;
  if (options.database) {
    path = *options.database;
  } else {
    scratch = std::filesystem::temp_directory_path() / fmt::format("librarian-fetch-{}.sqlite", ::getpid());
    std::filesystem::remove(*scratch);
    path = *scratch;
  }
  FetchReport report;
  const bool existing = std::filesystem::exists(path);
  if (!existing) report.stale = stale_first_call_numbers(generated.library, options.stale_bookcases, options.seed);
  library::LibraryDatabase database =
      existing ? library::LibraryDatabase::open(path)
               : create_library_database(path, *scene.library, generated.library, report.stale);
  for (const StaleEntry& s : report.stale) {
    spdlog::info("the database has {}'s first code stale: {} (the shelves begin with {})", s.bookcase, s.entered,
                 s.truth);
  }
  const library::CatalogEntry book = tasks::resolve_request(database, options.title, options.call_number);
  report.truth = truth_of(generated.library, *scene.library, book.call_number);
  report.truth.home_stale = book.home_bookcase != true_home(generated.library, book.call_number);
  report.truth.in_sight = in_sight(*scene.library, report.truth, options.task.viewer);
  spdlog::info("request: '{}' ({}); the truth: {}", book.title, book.call_number,
               report.truth.on_shelves
                   ? fmt::format("on {} module {} shelf {}{}", report.truth.bookcase, report.truth.module,
                                 report.truth.shelf, report.truth.misplaced ? ", out of place" : "")
                   : "missing from the shelves");
  // the books free around where it stands (or would)
  std::optional<std::array<double, 3>> centre;
  for (const scene::GeneratedBook& b : generated.library.books) {
    if (b.call_number == book.call_number) centre = b.position;
  }
  tasks::RobotSession robot(make_robot(RobotRequest{options.scene, options.seed, centre}));
  const std::shared_ptr<sim::SimSession> session = sim::find_session(robot.robot());
  if (!session) throw InputError("a refereed fetch needs the simulated robot (--driver sim)");
  tasks::start_robot(robot.robot());
  const std::unique_ptr<vision::OcrEngine> engine = vision::make_ocr_engine(options.engine);
  const kinematics::ArmModel arm = kinematics::librarian_arm_model();
  const SimulationCost before = cost_so_far(*session);
  const double start = session->world().time();
  session->world().record_contacts(true);
  std::optional<FetchFilm> filming;
  tasks::FetchObservers watched = observers;
  if (film) {
    filming.emplace(session, film, film_period, observers.views);
    watched.views = &*filming;
    if (!watched.grasp) watched.grasp = &*filming;
  }
  report.episode = tasks::run_fetch_task(robot.robot(), arm, *scene.library, database, catalog, book, *engine,
                                         options.task, watched);
  filming.reset();
  report.simulation = cost_since(before, *session);
  report.verdict_right = verdict_right(report.episode, report.truth);
  std::string target_geom;
  for (const scene::GeneratedBook& b : generated.library.books) {
    if (b.call_number == book.call_number) target_geom = "book_" + std::to_string(b.id);
  }
  report.collisions = collisions_of(session->world().contact_events(), report.episode, start, target_geom);
  if (const scene::GeneratedBook* held = book_in_gripper(session->world(), generated.library)) {
    report.wrong_book = held->call_number != book.call_number;
    report.delivered = report.episode.delivered && !report.wrong_book;
  }
  if (scratch) std::filesystem::remove(*scratch);
  return report;
}

}  // namespace librarian::evaluation
