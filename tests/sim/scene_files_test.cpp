// Every scene shipped in scenes/ reads, generates and loads in MuJoCo, its labels fit the
// texture budget, and its robot view is reachable.

#include <gtest/gtest.h>

#include "librarian/controllers/joint_motion.h"
#include "librarian/kinematics/inverse_kinematics.h"
#include "librarian/kinematics/librarian_arm.h"
#include "librarian/sim/sim_backend.h"
#include "support/paths.h"

namespace librarian::sim {
namespace {

std::vector<std::filesystem::path> scene_files() {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(testing::source_dir() / "scenes")) {
    // library descriptions live in scenes/libraries and are read through the scenes; the
    // benchmarks' suites in scenes/bench and the other batch suites in scenes/suites are
    // batch suites (tests/app/bench_command_test.cpp, tests/app/batch_command_test.cpp)
    const std::string folder = entry.path().parent_path().filename().string();
    if (entry.path().extension() == ".yaml" && folder != "libraries" && folder != "bench" && folder != "suites") {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(SceneFilesTest, EverySceneLoadsAndItsViewIsReachable) {
  const auto files = scene_files();
  ASSERT_GE(files.size(), 10u);
  const kinematics::ArmModel arm = kinematics::librarian_arm_model();
  for (const auto& file : files) {
    SCOPED_TRACE(file.string());
    const scene::SceneDescription scene = scene::load_scene_file(file);
    const scene::World world = scene::build_world(scene, 1);
    EXPECT_LT(world.files.size(), 90u);
    const auto model = load_world_model(world, file.string());
    EXPECT_LT(model->get()->ntex, 100);
    const hal::Pose2d base{scene.robot.base[0], scene.robot.base[1], scene.robot.base[2]};
    const Eigen::Vector3d target(scene.robot.view.target[0], scene.robot.view.target[1], scene.robot.view.target[2]);
    const auto view = controllers::look_at_from_base(target, scene.robot.view.distance, base);
    EXPECT_TRUE(kinematics::solve_ik(arm, view, kinematics::frames::kCamera, Eigen::VectorXd::Zero(7)).converged);
  }
}

}  // namespace
}  // namespace librarian::sim
