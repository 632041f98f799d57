// Books of a generated bookcase are free bodies resting on the boards: after settling they
// stay put (DESIGN.md section 5: box-box contacts in MuJoCo 2.2.2 have known bugs).

#include <gtest/gtest.h>

#include "librarian/sim/sim_backend.h"
#include "support/paths.h"

namespace librarian::sim {
namespace {

TEST(ScenePhysicsTest, FullBookcaseSettlesAndNoBookDriftsAMillimetreInFiveSeconds) {
  // scenes/bookcase.yaml: a UJI bookcase of 3 x 7 shelves, every book free and awake
  scene::SceneDescription scene = scene::load_scene_file(testing::source_dir() / "scenes/bookcase.yaml");
  scene.physics.sleep = false;
  const scene::World world = scene::build_world(scene, 1);
  const auto model = load_world_model(world, "bookcase");
  Data data(model);
  const mjModel* m = model->get();
  std::vector<int> bodies;
  for (const scene::GeneratedBook& book : world.library.books) {
    if (book.flags.missing) continue;
    ASSERT_TRUE(book.dynamic);
    bodies.push_back(model->id(mjOBJ_BODY, "book_" + std::to_string(book.id)));
  }
  ASSERT_GT(bodies.size(), 300u);
  mj_forward(m, data.get());
  const auto positions = [&] {
    std::vector<Eigen::Vector3d> p;
    for (int b : bodies) p.emplace_back(data->xpos[3 * b], data->xpos[3 * b + 1], data->xpos[3 * b + 2]);
    return p;
  };
  const std::vector<Eigen::Vector3d> placed = positions();
  while (data->time < 1.0) mj_step(m, data.get());  // settle
  const std::vector<Eigen::Vector3d> settled = positions();
  while (data->time < 6.0) mj_step(m, data.get());
  const std::vector<Eigen::Vector3d> later = positions();
  double settling = 0.0, drift = 0.0;
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    settling = std::max(settling, (settled[i] - placed[i]).norm());
    drift = std::max(drift, (later[i] - settled[i]).norm());
  }
  EXPECT_LT(drift, 1e-3) << "a book moved " << drift * 1000 << " mm after settling";
  EXPECT_LT(settling, 0.02) << "a book moved " << settling * 1000 << " mm while settling";
  EXPECT_EQ(data.warning_count(), 0);
  RecordProperty("drift_mm", std::to_string(drift * 1000));
}

}  // namespace
}  // namespace librarian::sim
