#include "librarian/app/fetch_command.h"

#include <iostream>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <string>

#include <spdlog/spdlog.h>

#include "librarian/app/cli.h"
#include "librarian/app/common_options.h"
#include "librarian/app/video_writer.h"
#include "librarian/bridge/lcm_robot.h"
#include "librarian/common/atomic_file.h"
#include "librarian/common/error.h"
#include "librarian/evaluation/fetch_referee.h"
#include "librarian/kinematics/librarian_arm.h"
#include "librarian/scene/scene_description.h"
#include "librarian/tasks/robot_session.h"
#include "librarian/vision/ocr_engine.h"

namespace librarian::app {
namespace {

struct FetchCommandOptions {
  SceneOptions scene;
  DriverOptions driver;
  std::string title;
  std::string book;
  std::string database;
  std::string catalog;
  std::string report;
  std::string engine = "tesseract";
  std::string views;
  std::string video;
  bool search_only = false;
  bool naive = false;
  int stale_bookcases = 0;
};

// every image the search's views grab, as DIR/<place>_<view>_<image>.png
class ViewWriter final : public tasks::ShelfReadingObserver {
 public:
  explicit ViewWriter(std::filesystem::path folder) : folder_(std::move(folder)) {
    std::filesystem::create_directories(folder_);
  }
  void on_view(const std::string& name, const cv::Mat& left) override {
    std::vector<unsigned char> png;
    if (!cv::imencode(".png", left, png)) throw RuntimeError("could not encode the view " + name + " as PNG");
    write_file_atomically(folder_ / (name + ".png"),
                          std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
  }

 private:
  std::filesystem::path folder_;
};

// the scene file a fetch runs on: --scene, or the library floor
std::filesystem::path fetch_scene(const FetchCommandOptions& o) {
  const std::filesystem::path scene =
      o.scene.scene.empty() ? std::filesystem::path("scenes/library.yaml") : *o.scene.scene_file();
  if (!std::filesystem::exists(scene)) {
    throw InputError(scene.string() +
                     ": no such scene file (fetch's default is scenes/library.yaml, from "
                     "the source tree's root)");
  }
  return scene;
}

// whether the episode answered the request: a refusal answers once the search ran (a drive
// that failed before it is a failure)
bool answered(const tasks::FetchResult& e, bool search_only) {
  const bool searched = !e.search.target.empty();
  return e.verdict == "absent" || (e.verdict == "refused" && searched) || e.delivered || (search_only && e.found);
}

// the report on stdout first, then in --report: a file that cannot be written does not lose it
void emit(const std::string& json, const FetchCommandOptions& o) {
  std::cout << json << std::endl;
  if (!o.report.empty()) write_file_atomically(o.report, json + "\n");
}

// the fetch on a robot with no referee behind it (a twin or the real one): it starts at its
// dock; the scene gives the library's map, the files its catalog and database, and the result
// is the robot's own account
int run_unrefereed_fetch(const FetchCommandOptions& o) {
  const std::string driver = "--driver " + o.driver.driver;
  if (o.catalog.empty())
    throw InputError(driver + " needs --catalog: the library's catalog (librarian scene writes one)");
  if (o.database.empty() || !std::filesystem::exists(o.database)) {
    throw InputError(driver + " needs --database naming the library's database (librarian scene writes " +
                     "DIR/library.sqlite): " + (o.database.empty() ? "none given" : o.database + " does not exist"));
  }
  if (o.stale_bookcases > 0 || !o.video.empty())
    throw InputError("--stale-bookcases and --video are the simulator referee's: choose --driver sim");
  const scene::SceneDescription scene = scene::load_scene_or_default(fetch_scene(o));
  if (!scene.library) throw InputError(scene.source + ": a fetch needs a scene with a library (the `library` key)");
  const tasks::Catalog catalog = tasks::Catalog::load_file(o.catalog);
  library::LibraryDatabase database = library::LibraryDatabase::open(o.database);
  const library::CatalogEntry book =
      tasks::resolve_request(database, o.title.empty() ? std::nullopt : std::optional(o.title),
                             o.book.empty() ? std::nullopt : std::optional(o.book));
  const std::unique_ptr<vision::OcrEngine> engine = vision::make_ocr_engine(o.engine);
  const kinematics::ArmModel arm = kinematics::librarian_arm_model();
  tasks::RobotSession robot(
      robot_maker(o.driver, o.scene.gl)(evaluation::RobotRequest{o.scene.scene_file(), o.scene.seed, std::nullopt}));
  tasks::start_robot(robot.robot());
  tasks::FetchTaskOptions task;
  task.search_only = o.search_only;
  task.naive_search = o.naive;
  std::optional<ViewWriter> views;
  if (!o.views.empty()) views.emplace(o.views);
  tasks::FetchObservers observers;
  observers.views = views ? &*views : nullptr;
  tasks::FetchResult result =
      tasks::run_fetch_task(robot.robot(), arm, *scene.library, database, catalog, book, *engine, task, observers);
  // a device error of a robot on the wire says why: its link went quiet
  if (const auto link = bridge::find_lcm_link(robot.robot()); link && link->lost())
    result.reason += " (the link to the robot was lost: nothing from it within the link timeout)";
  emit(tasks::to_json(result).dump(2), o);
  return answered(result, o.search_only) ? kSuccess : kRuntimeFailure;
}

int run_fetch_command(const FetchCommandOptions& o) {
  if (o.driver.driver != "sim") return run_unrefereed_fetch(o);
  if (!o.catalog.empty())
    throw InputError("--catalog is for drivers other than sim: the simulator's referee reads the scene's own books");
  evaluation::RefereedFetchOptions options;
  options.scene = fetch_scene(o);
  options.seed = o.scene.seed;
  if (!o.title.empty()) options.title = o.title;
  if (!o.book.empty()) options.call_number = o.book;
  if (!o.database.empty()) options.database = o.database;
  options.engine = o.engine;
  options.task.search_only = o.search_only;
  options.task.naive_search = o.naive;
  options.stale_bookcases = o.stale_bookcases;
  std::optional<ViewWriter> views;
  if (!o.views.empty()) views.emplace(o.views);
  tasks::FetchObservers observers;
  observers.views = views ? &*views : nullptr;
  // the video plays at twice the simulated speed: a frame each 0.2 s, 10 frames a second
  std::optional<VideoFile> video;
  evaluation::FetchFilm::FrameSink film;
  if (!o.video.empty()) {
    if (!is_video_file(o.video)) throw InputError(o.video + ": --video writes an .mp4 or .avi file");
    film = [&](const cv::Mat& frame) {
      if (!video) video.emplace(o.video, 10.0, frame.size());
      video->add(frame);
    };
  }
  const evaluation::FetchReport report =
      evaluation::run_refereed_fetch(robot_maker(o.driver, o.scene.gl), options, observers, film, 0.2);
  if (video) {
    video->finish();
    spdlog::info("video: {} ({} frames, {})", o.video, video->frames(), video->codec());
  }
  emit(evaluation::to_json(report).dump(2), o);
  return answered(report.episode, o.search_only) ? kSuccess : kRuntimeFailure;
}

}  // namespace

std::function<int()> add_fetch_command(CLI::App& app) {
  auto o = std::make_shared<FetchCommandOptions>();
  CLI::App* command = app.add_subcommand(
      "fetch",
      "Fetch a book on request: the catalog gives its call number, the library database the bookcase; the base drives "
      "there on the library map (its odometry and laser), the bookcase search of paper 001 reads labels until it "
      "finds the book (or says it is absent), the grasp takes it out, and the base carries it to the delivery point "
      "and goes back to its dock. With --driver sim the referee sets up the simulated library and scores the verdict "
      "against the ground truth; on other drivers (a twin, the real robot) the robot starts at its dock and the "
      "report is its own account (--catalog and --database name the library's files). Prints the report as JSON; exit "
      "0 for an answer (delivered, absent, refused), 1 for a failure, 2 for a "
      "request the catalog does not hold.");
  add_scene_options(*command, o->scene);
  add_driver_options(*command, o->driver);
  command->add_option("--title", o->title, "Title of the book, as the catalog has it (case and spaces aside)");
  command->add_option("--book", o->book, "Call number of the book");
  command->add_option("--database", o->database,
                      "The library database (SQLite) the robot reads and updates. With --driver sim it is created from "
                      "the scene when it does not exist (default: a fresh one for this episode); other drivers need "
                      "an existing one (librarian scene writes DIR/library.sqlite)");
  command->add_option("--catalog", o->catalog,
                      "The library's catalog file (needed by drivers other than sim, whose scene has its own; "
                      "librarian scene writes DIR/catalog.tsv)");
  command->add_option("--report", o->report, "Also write the report (JSON) to this file");
  command->add_option("--engine", o->engine, "OCR engine (default tesseract)")
      ->check(CLI::IsMember(vision::ocr_engine_names()));
  command->add_option("--views", o->views, "Write every image the search's views grab into this folder (PNG)");
  command->add_option("--video", o->video,
                      "Film the episode into this .mp4 or .avi file: the simulated world from behind the robot over "
                      "the last image its camera grabbed, a frame each 0.2 s of simulated time at 10 frames/s (twice "
                      "the simulated speed)");
  command->add_flag("--search-only", o->search_only, "Stop once the search has its verdict: no grasp, no delivery");
  command->add_flag("--naive", o->naive,
                    "Search with the naive baseline: every shelf of the predicted bookcase, left to right, until the "
                    "book is read (it records nothing in the database)");
  command
      ->add_option("--stale-bookcases", o->stale_bookcases,
                   "Bookcases (never the first) whose first call number a new database has stale, 2 to 12 books "
                   "off, as after books were shifted (default 0)")
      ->check(CLI::Range(0, 20));
  return [o] {
    if (o->title.empty() == o->book.empty())
      throw InputError("fetch: give the book by --title or by --book, one of them");
    return run_fetch_command(*o);
  };
}

}  // namespace librarian::app
