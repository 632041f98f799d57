#include "librarian/scene/mjcf_writer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "librarian/sim/sim_backend.h"

namespace librarian::scene {
namespace {

TEST(MjcfWriterTest, SameSceneGivesSameText) {
  const SceneDescription scene = load_scene_string(default_scene_yaml(), "default");
  EXPECT_EQ(world_mjcf(scene), world_mjcf(scene));
  EXPECT_THAT(world_mjcf(scene), ::testing::HasSubstr("<include file=\"librarian_robot.xml\"/>"));
}

TEST(MjcfWriterTest, WorldLoadsInMujocoWithShelfBoxesAndBuffer) {
  const SceneDescription scene = load_scene_string(
      "camera: {width: 800, height: 300}\nshelf:\n  boards: 3\n  boxes:\n    - {name: a, board: 1}\n", "s");
  const auto model = sim::load_scene_model(scene);
  const mjModel* m = model->get();
  EXPECT_GE(mj_name2id(m, mjOBJ_GEOM, "box_a"), 0);
  EXPECT_GE(mj_name2id(m, mjOBJ_GEOM, "shelf_board2"), 0);
  EXPECT_LT(mj_name2id(m, mjOBJ_GEOM, "shelf_board3"), 0);
  EXPECT_EQ(m->vis.global.offwidth, 800);
  EXPECT_EQ(m->vis.global.offheight, 300);
  EXPECT_GE(mj_name2id(m, mjOBJ_CAMERA, "camera_left"), 0);
}

TEST(MjcfWriterTest, BoxesStandOnTheirBoard) {
  const SceneDescription scene = load_scene_string(
      "shelf:\n  position: [2, 1]\n  yaw: 0\n  boxes:\n    - {name: a, board: 2, offset: 0.1, size: [0.1, 0.2, 0.3]}\n", "s");
  const auto model = sim::load_scene_model(scene);
  sim::Data data(model);
  mj_forward(model->get(), data.get());
  const int geom = model->id(mjOBJ_GEOM, "box_a");
  const mjtNum* center = data->geom_xpos + 3 * geom;
  // shelf frame: x along the shelf from its middle, y into it; yaw 0 keeps the world's axes
  EXPECT_NEAR(center[0], 2.0 - 0.5 + 0.02 + 0.1 + 0.05, 1e-9);
  EXPECT_NEAR(center[1], 1.0 + 0.01 + 0.1, 1e-9);
  EXPECT_NEAR(center[2], scene.board_top(2) + 0.15, 1e-9);
}

}  // namespace
}  // namespace librarian::scene
