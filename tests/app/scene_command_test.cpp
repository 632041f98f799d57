#include "librarian/app/scene_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "librarian/lcc/call_number.h"
#include "librarian/library/library_database.h"
#include "librarian/sim/model.h"
#include "librarian/tasks/catalog.h"
#include "support/paths.h"
#include "support/run_command.h"

namespace librarian::app {
namespace {

using ::testing::HasSubstr;
using testing::run_librarian;
using testing::TempDir;

constexpr const char* kSmallScene = R"(name: small
library:
  buildings:
    - id: m
      floors:
        - id: g
          bookcases:
            - {id: S1, pose: [1.2, 0.0, -90], modules: 1, shelves: 3, height: 0.9}
)";

TEST(SceneCommandTest, WritesALoadableSceneAndItsGroundTruth) {
  TempDir dir("scene_cmd");
  const auto result = run_librarian("scene --seed 4 --out " + (dir.path() / "a").string());
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  const nlohmann::json summary = nlohmann::json::parse(result.stdout_text);
  EXPECT_GT(summary.at("books").get<int>(), 300);
  EXPECT_LT(summary.at("atlas_pages").get<int>(), 100);  // MuJoCo 2.2.2 renders at most 100 textures
  // MuJoCo loads it from disk, with its included robot and label atlas
  const auto model = sim::Model::from_file(dir.path() / "a" / "scene.xml");
  EXPECT_GT(model->get()->ngeom, 2 * 300);  // a box and a label for every book
  EXPECT_GE(model->get()->ntex, 1);
  const nlohmann::json manifest = nlohmann::json::parse(testing::read_file(dir.path() / "a" / "manifest.json"));
  EXPECT_EQ(manifest.at("books").size(), summary.at("books").get<std::size_t>());
  // the library's catalog, with every book's height and no thickness or mass
  const tasks::Catalog catalog = tasks::Catalog::load_file(dir.path() / "a" / "catalog.tsv");
  EXPECT_GE(catalog.size(), summary.at("books").get<std::size_t>());
  EXPECT_TRUE(catalog.records().front().height_cm.has_value());
}

TEST(SceneCommandTest, SameSeedGivesByteIdenticalFiles) {
  TempDir dir("scene_same");
  const auto scene = dir.path() / "small.yaml";
  std::ofstream(scene) << kSmallScene;
  for (const char* name : {"a", "b"}) generate_scene(scene, 9, dir.path() / name);
  generate_scene(scene, 10, dir.path() / "c");
  for (const char* file : {"scene.xml", "manifest.json", "labels0.png", "librarian_robot.xml"}) {
    EXPECT_EQ(testing::read_file(dir.path() / "a" / file), testing::read_file(dir.path() / "b" / file)) << file;
  }
  EXPECT_NE(testing::read_file(dir.path() / "a" / "manifest.json"),
            testing::read_file(dir.path() / "c" / "manifest.json"));
}

TEST(SceneCommandTest, ALibrarysDatabaseIsWrittenOnceAndKeptAfter) {
  TempDir dir("scene_database");
  const auto scene = dir.path() / "small.yaml";
  std::ofstream(scene) << kSmallScene;
  const SceneReport first = generate_scene(scene, 9, dir.path() / "a");
  ASSERT_EQ(first.database, dir.path() / "a" / "library.sqlite");
  EXPECT_FALSE(first.database_kept);
  std::optional<std::string> written;
  {
    library::LibraryDatabase database = library::LibraryDatabase::open(first.database);
    const tasks::Catalog catalog = tasks::Catalog::load_file(dir.path() / "a" / "catalog.tsv");
    EXPECT_EQ(database.catalog_size(), catalog.size());
    written = database.first_call_number("S1");
    ASSERT_TRUE(written);
    // what a search learned
    database.set_first_call_number("S1", lcc::parse_or_throw(catalog.in_shelf_order()[3]));
  }
  const SceneReport again = generate_scene(scene, 9, dir.path() / "a");
  EXPECT_TRUE(again.database_kept);
  const library::LibraryDatabase kept = library::LibraryDatabase::open(again.database);
  EXPECT_NE(kept.first_call_number("S1"), written);
  for (const auto& entry : std::filesystem::directory_iterator(dir.path() / "a"))
    EXPECT_EQ(entry.path().string().find(".making-"), std::string::npos) << entry.path();
}

TEST(SceneCommandTest, BadSceneFilesNameTheFileKeyAndLine) {
  TempDir dir("scene_bad");
  const auto bad = dir.path() / "bad.yaml";
  std::ofstream(bad)
      << "name: x\nlibrary:\n  buildings:\n    - id: m\n      floors:\n        - id: g\n          bookcases:\n"
         "            - {id: S1, pose: [0, 0, 0], shelfs: 3}\n";
  const auto result = run_librarian("scene --scene " + bad.string() + " --out " + (dir.path() / "out").string());
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.stderr_text, HasSubstr(bad.string() + ":8:"));
  EXPECT_THAT(result.stderr_text, HasSubstr("shelfs"));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "out" / "scene.xml"));

  const auto crowded = dir.path() / "crowded.yaml";
  std::ofstream(crowded)
      << "name: x\nlibrary:\n  buildings:\n    - id: m\n      floors:\n        - id: g\n          bookcases:\n"
         "            - {id: S1, pose: [0, 0, 0], module_width: 0.2}\nbooks:\n  width: [0.19, 0.2]\n";
  const auto too_wide = run_librarian("scene --scene " + crowded.string() + " --out " + (dir.path() / "out").string());
  EXPECT_EQ(too_wide.exit_code, 2);
  EXPECT_THAT(too_wide.stderr_text, HasSubstr("too narrow for a single book"));
  EXPECT_THAT(too_wide.stderr_text, HasSubstr(crowded.string()));

  const auto fonts = dir.path() / "fonts.yaml";
  std::ofstream(fonts) << kSmallScene << "labels:\n  fonts: [NoSuchFont.ttf]\n";
  const auto no_font = run_librarian("scene --scene " + fonts.string() + " --out " + (dir.path() / "out").string());
  EXPECT_EQ(no_font.exit_code, 2);
  EXPECT_THAT(no_font.stderr_text, HasSubstr(fonts.string() + ": labels: font 'NoSuchFont.ttf'"));
}

}  // namespace
}  // namespace librarian::app
