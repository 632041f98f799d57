#include "librarian/evaluation/fetch_referee.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "librarian/common/error.h"
#include "librarian/scene/scene_description.h"
#include "librarian/sim/sim_backend.h"
#include "support/paths.h"
#include "support/sim_robots.h"

namespace librarian::evaluation {
namespace {

using ::testing::HasSubstr;

// seed 1 of scenes/library.yaml: a book on A2's fourth shelf. (The search's decisions, an absent
// book's among them, are tested on scripted shelves: tests/search; a search that ends absent
// takes some twenty views, minutes of simulation, and runs in the fetch batches instead.)
constexpr const char* kOnTheShelves = "HC9382.23 .D5 1951 v.5";

RobotMaker sim_maker() { return ::librarian::testing::make_sim_robot; }

RefereedFetchOptions library_request() {
  RefereedFetchOptions options;
  options.scene = ::librarian::testing::source_dir() / "scenes/library.yaml";
  options.seed = 1;
  return options;
}

TEST(FetchRefereeTest, FetchesABookFromTheDockToTheDeliveryPointAndBack) {
  RefereedFetchOptions options = library_request();
  options.call_number = kOnTheShelves;
  const FetchReport report = run_refereed_fetch(sim_maker(), options);
  const nlohmann::json json = to_json(report);
  ASSERT_TRUE(report.verdict_right) << json.dump(1);
  EXPECT_EQ(report.episode.verdict, "found");
  ASSERT_TRUE(report.episode.grasp.has_value());
  EXPECT_TRUE(report.episode.grasp->success) << json["grasp"].dump(1);
  EXPECT_TRUE(report.episode.delivered);
  EXPECT_TRUE(report.delivered) << "the referee finds the book in the gripper";
  EXPECT_FALSE(report.wrong_book);
  EXPECT_TRUE(report.episode.returned);
  EXPECT_TRUE(report.collisions.empty()) << json["collisions"].dump(1);
  for (const char* phase : {"navigate", "search", "grasp", "deliver", "return"}) {
    EXPECT_GT(json["time_s"][phase].get<double>(), 0.0) << phase;
  }
  EXPECT_GT(report.episode.base_path_m, 15.0);  // to A2, to the desk and back to the dock
  EXPECT_NEAR(report.episode.search.label.position, report.truth.position, 0.02);
}

TEST(FetchRefereeTest, ARequestTheCatalogDoesNotHoldIsAnInputError) {
  RefereedFetchOptions options = library_request();
  options.title = "A Book No Library Has";
  EXPECT_THAT([&] { run_refereed_fetch(sim_maker(), options); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("no book titled 'A Book No Library Has'")));
  options.title.reset();
  options.call_number = "QA76 .Z9 1800";
  EXPECT_THAT([&] { run_refereed_fetch(sim_maker(), options); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("not in the catalog")));
  options.call_number = "not a call number";
  EXPECT_THROW(run_refereed_fetch(sim_maker(), options), InputError);
}

TEST(FetchRefereeTest, TheDatabaseHoldsTheCatalogAndEachBookcasesFirstCode) {
  const scene::SceneDescription scene = scene::load_scene_file(*library_request().scene);
  const scene::World world = scene::build_world(scene, 1);
  ::librarian::testing::TempDir dir("fetch_database");
  library::LibraryDatabase database =
      create_library_database(dir.path() / "library.sqlite", *scene.library, world.library);
  EXPECT_EQ(database.catalog_size(), world.library.books.size());
  for (const auto& [bookcase, first] : world.library.first_call_numbers) {
    EXPECT_EQ(database.first_call_number(bookcase), first);
  }
  EXPECT_EQ(database.locate(lcc::parse_or_throw(kOnTheShelves))->bookcase, "A2");
}

TEST(FetchRefereeTest, StaleFirstCodesAreOffByAFewBooksAndNeverTheFirstBookcases) {
  const scene::SceneDescription scene = scene::load_scene_file(*library_request().scene);
  const scene::World world = scene::build_world(scene, 1);
  EXPECT_TRUE(stale_first_call_numbers(world.library, 0, 1).empty());
  const std::vector<StaleEntry> stale = stale_first_call_numbers(world.library, 3, 1);
  ASSERT_EQ(stale.size(), 3u);
  const auto& firsts = world.library.first_call_numbers;
  for (const StaleEntry& s : stale) {
    EXPECT_NE(s.bookcase, firsts.front().first);
    EXPECT_NE(s.entered, s.truth);
    // the entry stays between the neighbours' first codes
    for (std::size_t i = 1; i < firsts.size(); ++i) {
      if (firsts[i].first != s.bookcase) continue;
      EXPECT_EQ(s.truth, firsts[i].second);
      EXPECT_TRUE(lcc::compare(lcc::parse_or_throw(s.entered), lcc::parse_or_throw(firsts[i - 1].second)) > 0);
      if (i + 1 < firsts.size()) {
        EXPECT_TRUE(lcc::compare(lcc::parse_or_throw(s.entered), lcc::parse_or_throw(firsts[i + 1].second)) < 0);
      }
    }
  }
  EXPECT_EQ(stale_first_call_numbers(world.library, 3, 1)[0].entered, stale[0].entered);  // the seed's
  EXPECT_THROW(stale_first_call_numbers(world.library, 21, 1), InputError);
}

TEST(FetchRefereeTest, AStaleDatabaseSendsTheFirstRequestsToTheWrongBookcase) {
  const scene::SceneDescription scene = scene::load_scene_file(*library_request().scene);
  const scene::World world = scene::build_world(scene, 1);
  const std::vector<StaleEntry> stale = stale_first_call_numbers(world.library, 2, 1);
  ::librarian::testing::TempDir dir("fetch_stale");
  library::LibraryDatabase database =
      create_library_database(dir.path() / "library.sqlite", *scene.library, world.library, stale);
  for (const StaleEntry& s : stale) EXPECT_EQ(database.first_call_number(s.bookcase), s.entered);
  const std::vector<std::string> requests = fetch_requests(library_request().scene, 1, 10, 2);
  ASSERT_EQ(requests.size(), 10u);
  // up to two astray books per entry lead; each lies between an entry and its truth
  const auto astray = [&](const std::string& code) {
    const lcc::CallNumber c = lcc::parse_or_throw(code);
    for (const StaleEntry& s : stale) {
      const lcc::CallNumber a = lcc::parse_or_throw(s.entered), b = lcc::parse_or_throw(s.truth);
      const bool earlier = lcc::compare(a, b) < 0;
      const lcc::CallNumber& low = earlier ? a : b;
      const lcc::CallNumber& high = earlier ? b : a;
      if (lcc::compare(c, low) >= 0 && lcc::compare(c, high) < 0) return true;
    }
    return false;
  };
  EXPECT_TRUE(astray(requests[0])) << requests[0];
  EXPECT_TRUE(astray(requests[2])) << requests[2];
  EXPECT_EQ(fetch_requests(library_request().scene, 1, 10, 0).size(), 10u);
  EXPECT_THROW(fetch_requests(library_request().scene, 1, 10, 21), InputError);
}

}  // namespace
}  // namespace librarian::evaluation
