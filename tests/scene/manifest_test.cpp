#include "librarian/scene/manifest.h"

#include <gtest/gtest.h>

namespace librarian::scene {
namespace {

TEST(ManifestTest, HoldsTheGroundTruthOfEveryBook) {
  const SceneDescription scene = load_scene_string(default_scene_yaml(), "default");
  const World world = build_world(scene, 8);
  const nlohmann::json manifest = manifest_json(scene, world, 8);
  EXPECT_EQ(manifest.at("seed"), 8);
  EXPECT_EQ(manifest.at("bookcases").size(), 1u);
  ASSERT_EQ(manifest.at("books").size(), world.library.books.size());
  const nlohmann::json& book = manifest.at("books")[10];
  for (const char* key : {"id", "call_number", "title", "bookcase", "module", "shelf", "slot", "pose", "size",
                          "label_corners", "flags"}) {
    EXPECT_TRUE(book.contains(key)) << key;
  }
  for (const char* flag : {"misplaced", "tilted", "pressed", "faded_label", "missing"}) {
    EXPECT_TRUE(book.at("flags").contains(flag)) << flag;
  }
  EXPECT_EQ(book.at("label_corners").size(), 4u);
  EXPECT_EQ(book.at("call_number"), world.library.books[10].call_number);
}

}  // namespace
}  // namespace librarian::scene
