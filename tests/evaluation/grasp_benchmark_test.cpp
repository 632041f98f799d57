#include "librarian/evaluation/grasp_benchmark.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "librarian/common/error.h"
#include "librarian/evaluation/grasp_referee.h"
#include "librarian/scene/procedural_library.h"
#include "librarian/scene/scene_description.h"
#include "librarian/sim/sim_backend.h"
#include "support/exact_camera.h"
#include "support/paths.h"
#include "support/sim_robots.h"

namespace librarian::evaluation {
namespace {

using ::testing::HasSubstr;

constexpr const char* kBook = "QA791.84 .P641 X3 2013";

// robots of the sim backend, as the command line makes them; counts how many
struct SimMaker {
  int made = 0;
  RobotMaker maker() {
    return [this](const RobotRequest& request) {
      ++made;
      return testing::make_sim_robot(request);
    };
  }
};

RobotMaker not_simulated() {
  return [](const RobotRequest&) { return hal::Robot{}; };
}

TEST(GraspBenchmarkTest, BenchmarkBooksAreFreeAndHaveFreeNeighbours) {
  const std::vector<std::string> books = benchmark_books(std::nullopt, 1, 3);
  ASSERT_EQ(books.size(), 3u);
  EXPECT_EQ(books.front(), kBook);
  const std::string tilted = (testing::source_dir() / "scenes/grasp/tilted_books.yaml").string();
  EXPECT_FALSE(benchmark_books(std::filesystem::path(tilted), 1, 3, true).empty());
}

TEST(GraspBenchmarkTest, BooksDrawnFromEveryShelfTakeEachHeightInTurnAndFollowTheSeed) {
  const std::filesystem::path scene = testing::source_dir() / "scenes/grasp/whole_bookcase.yaml";
  const std::vector<std::string> first = benchmark_books(scene, 7, 9, false, BookDraw::every_shelf);
  ASSERT_EQ(first.size(), 9u);
  EXPECT_EQ(benchmark_books(scene, 7, 9, false, BookDraw::every_shelf), first);
  EXPECT_NE(benchmark_books(scene, 8, 9, false, BookDraw::every_shelf), first);
  const scene::World world = scene::build_world(scene::load_scene_file(scene), 7);
  const auto shelf = [&](std::size_t k) { return find_shelved_book(world.library, first[k]).shelf; };
  // the first seven are seven heights; the next two come round again, in the same order
  std::set<int> shelves;
  for (std::size_t k = 0; k < 7; ++k) EXPECT_TRUE(shelves.insert(shelf(k)).second) << first[k];
  EXPECT_EQ(shelves.size(), 7u);
  EXPECT_EQ(shelf(7), shelf(0));
  EXPECT_EQ(shelf(8), shelf(1));
  // most are welded in the generated scene: the draw is not limited to the free books
  int welded = 0;
  for (const std::string& code : first) welded += find_shelved_book(world.library, code).dynamic ? 0 : 1;
  EXPECT_GT(welded, 0);
}

// taught with the camera as calibrated (exact); each seed's camera then errs around it
TEST(GraspBenchmarkTest, TheBuiltInFeatureTargetIsWhatTheCalibrationLearns) {
  SimMaker sim;
  testing::TempDir dir("exact_camera");
  const std::filesystem::path scene = dir.path() / "default_exact_camera.yaml";
  std::ofstream(scene) << testing::with_exact_camera(scene::default_scene_yaml());
  const tasks::FeatureCalibration learned = calibrate_grasp_feature(sim.maker(), scene, 1);
  const tasks::FeatureCalibration built_in = tasks::default_feature_calibration();
  EXPECT_NEAR(learned.x, built_in.x, 1e-6);
  EXPECT_NEAR(learned.depth, built_in.depth, 1e-6);
  EXPECT_DOUBLE_EQ(learned.width, built_in.width);
  EXPECT_EQ(sim.made, 1);
}

// a book the catalog records beyond the limits is refused before any robot is made
// the catalog does not record a book's thickness: the robot sees the spine before it
// refuses it, and nothing touches the book
TEST(GraspBenchmarkTest, ABookSeenTooWideIsRefusedBeforeAnythingTouchesIt) {
  SimMaker sim;
  RefereedGraspOptions options;
  options.scene = testing::source_dir() / "scenes/grasp/beyond_limits.yaml";
  options.book = "L2133.99 .M7 2007";
  const GraspReport report = run_refereed_grasp(sim.maker(), options);
  EXPECT_TRUE(report.episode.refused);
  EXPECT_EQ(report.episode.failure, controllers::GraspFailure::refused_too_wide);
  EXPECT_THAT(report.episode.reason, HasSubstr("refused before touching: the spine is seen 100 mm wide"));
  EXPECT_FALSE(report.episode.grasp_ran);
  ASSERT_TRUE(report.episode.seen_width_m);
  EXPECT_NEAR(*report.episode.seen_width_m * 100.0, report.book_width_cm, 0.2);
  EXPECT_GT(report.book_width_cm, 9.5);
  EXPECT_EQ(sim.made, 1);
  EXPECT_EQ(to_json(report)["failure"], "refused_too_wide");
}

TEST(GraspBenchmarkTest, TheRefereeNeedsTheSimulatorAndGoodOptions) {
  RefereedGraspOptions options;
  options.book = kBook;
  EXPECT_THAT([&] { run_refereed_grasp(not_simulated(), options); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("needs the simulator")));
  EXPECT_THROW(calibrate_grasp_feature(not_simulated(), std::nullopt, 1), InputError);
  options.setup_error = 0.5;
  EXPECT_THAT([&] { run_refereed_grasp(not_simulated(), options); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("--setup-error")));
  GraspBenchmarkOptions benchmark;
  benchmark.first_seed = 3;
  benchmark.last_seed = 2;
  EXPECT_THROW(run_grasp_benchmark(not_simulated(), benchmark), InputError);
}

// the robot of a refereed grasp is made with the books around its book free, even where the
// scene's view leaves that book welded
TEST(GraspBenchmarkTest, ARefereedGraspAsksForItsBooksPlaceAsThePhysicsCentre) {
  const scene::World world =
      scene::build_world(scene::load_scene_file(testing::source_dir() / "scenes/default.yaml"), 1);
  const scene::GeneratedBook* welded = nullptr;
  for (const scene::GeneratedBook& b : world.library.books) {
    if (!b.flags.missing && !b.dynamic) welded = &b;
  }
  ASSERT_NE(welded, nullptr);
  RefereedGraspOptions options;
  options.scene = testing::source_dir() / "scenes/default.yaml";
  options.book = welded->call_number;
  std::optional<RobotRequest> asked;
  const RobotMaker recording = [&](const RobotRequest& request) {
    asked = request;
    return hal::Robot{};
  };
  EXPECT_THROW(run_refereed_grasp(recording, options), InputError);  // not simulated
  ASSERT_TRUE(asked.has_value());
  ASSERT_TRUE(asked->physics_centre.has_value());
  EXPECT_EQ(*asked->physics_centre, welded->position);
  EXPECT_EQ(asked->seed, 1u);
}

// the totals count by code: a grasp that errs after its robot is made (here the referee
// refuses a robot that is not simulated) is that book's failure, and the next book is tried
TEST(GraspBenchmarkTest, ABookThatCannotBeRunIsAFailureOfThatBookAlone) {
  GraspBenchmarkOptions options;
  options.scenes = {testing::source_dir() / "scenes/default.yaml"};
  options.first_seed = options.last_seed = 1;
  options.books_per_seed = 2;
  int made = 0;
  const RobotMaker counted = [&](const RobotRequest&) {
    ++made;
    return hal::Robot{};
  };
  const GraspBenchmark b = run_grasp_benchmark(counted, options);
  EXPECT_EQ(made, 2);
  EXPECT_EQ(b.attempts, 2);
  EXPECT_EQ(b.successes, 0);
  ASSERT_EQ(b.grasps.size(), 2u);
  for (const nlohmann::json& grasp : b.grasps) {
    EXPECT_EQ(grasp["failure"], "error");
    EXPECT_THAT(grasp["reason"].get<std::string>(), HasSubstr("error: "));
    EXPECT_EQ(grasp["scene"], options.scenes[0].string());
  }
  EXPECT_NE(b.grasps[0]["book"], b.grasps[1]["book"]);
  EXPECT_THAT(format_table(b), HasSubstr("| grasp success | 0.000 (0/2) |"));
  EXPECT_EQ(to_json(b)["attempts"], 2);
}

// a robot that cannot be made is the benchmark's failure, not every book's; a scene that
// does not load is found before any robot is made
TEST(GraspBenchmarkTest, ARobotThatCannotBeMadeOrASceneThatDoesNotLoadEndsTheBenchmark) {
  GraspBenchmarkOptions options;
  options.scenes = {testing::source_dir() / "scenes/default.yaml"};
  options.first_seed = 1;
  options.last_seed = 2;
  int made = 0;
  const RobotMaker refusing = [&](const RobotRequest&) -> hal::Robot {
    ++made;
    throw InputError("robot.yaml: unknown key 'colour'");
  };
  EXPECT_THAT([&] { run_grasp_benchmark(refusing, options); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("unknown key 'colour'")));
  EXPECT_EQ(made, 1);
  options.scenes.push_back(testing::source_dir() / "scenes/no_such_scene.yaml");
  EXPECT_THAT([&] { run_grasp_benchmark(refusing, options); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("no_such_scene.yaml")));
  EXPECT_EQ(made, 1);
}

// every refusal explained: only a refusal for size or mass of a book truly beyond the limits
// is right; out of reach is a failure on the benchmark, counted apart
TEST(GraspBenchmarkTest, RefusalsAreScoredByTheirReason) {
  const auto report = [](controllers::GraspFailure failure) {
    GraspReport r;
    r.episode.refused = controllers::is_refusal(failure);
    r.episode.failure = failure;
    return r;
  };
  GraspBenchmark b;
  add_to_totals(report(controllers::GraspFailure::refused_too_wide), true, b);
  EXPECT_EQ(b.refusals, 1);
  add_to_totals(report(controllers::GraspFailure::refused_too_wide), false, b);
  EXPECT_EQ(b.wrong_refusals, 1);
  add_to_totals(report(controllers::GraspFailure::refused_out_of_reach), false, b);
  add_to_totals(report(controllers::GraspFailure::refused_out_of_reach), true, b);
  EXPECT_EQ(b.out_of_reach, 2);
  EXPECT_EQ(b.refusals, 1);
  EXPECT_EQ(b.wrong_refusals, 1);
  EXPECT_EQ(b.missed_refusals, 1);
  EXPECT_EQ(b.attempts, 2);  // the wrong refusal and the book within the limits out of reach
  EXPECT_EQ(b.successes, 0);
  EXPECT_EQ(to_json(b)["out_of_reach"], 2);
  EXPECT_THAT(format_table(b), HasSubstr("| refused out of reach (counted as failures) | 2 |"));
}

}  // namespace
}  // namespace librarian::evaluation
