// Speed of the foundation: stereo rendering at 640x240 with OSMesa, one physics step of the
// robot in the default scene, and the arm's kinematics.

#include <benchmark/benchmark.h>

#include <random>

#include "librarian/kinematics/inverse_kinematics.h"
#include "librarian/kinematics/librarian_arm.h"
#include "librarian/sim/sim_backend.h"

namespace librarian {
namespace {

// the robot before a plain shelf: the robot model's own cost
scene::SceneDescription plain_scene() {
  return scene::load_scene_file(LIBRARIAN_SOURCE_DIR "/scenes/plain_shelf.yaml");
}

// grabs and retrieves stereo pairs through the camera interface, OSMesa, 640x240
void measure_stereo_pairs(benchmark::State& state, scene::SceneDescription scene) {
  sim::SimBackendOptions options;
  options.scene = std::move(scene);
  options.gl = sim::GlBackend::osmesa;
  hal::Robot robot = sim::make_sim_robot(std::make_shared<sim::SimSession>(std::move(options)));
  robot.start();
  cv::Mat left, right;
  for (auto _ : state) {
    robot.camera->grab();
    robot.camera->retrieve(hal::CameraSide::left, left);
    robot.camera->retrieve(hal::CameraSide::right, right);
    benchmark::DoNotOptimize(left.data);
  }
  state.counters["pairs_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_RenderStereoPair(benchmark::State& state) {
  measure_stereo_pairs(state, plain_scene());
  state.SetLabel("640x240, OSMesa, plain shelf");
}

// the same in front of a full bookcase (scenes/bookcase.yaml, about 400 books)
void BM_RenderStereoPairFullBookcase(benchmark::State& state) {
  measure_stereo_pairs(state, scene::load_scene_file(LIBRARIAN_SOURCE_DIR "/scenes/bookcase.yaml"));
}
BENCHMARK(BM_RenderStereoPairFullBookcase)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK(BM_RenderStereoPair)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PhysicsStep(benchmark::State& state) {
  sim::RobotWorld world(sim::load_scene_model(plain_scene()));
  const scene::SceneDescription scene = plain_scene();
  world.set_start(Eigen::Vector3d::Zero(), Eigen::Map<const Eigen::VectorXd>(scene.robot.arm.data(), 7), 0.02);
  Eigen::VectorXd velocity = Eigen::VectorXd::Zero(7);
  velocity[0] = 0.1;
  for (auto _ : state) {
    world.command_arm_velocity(velocity);
    world.advance(world.timestep());
  }
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["realtime_factor"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * world.timestep(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PhysicsStep)->Unit(benchmark::kMicrosecond);

void BM_ForwardKinematicsAndJacobian(benchmark::State& state) {
  const kinematics::ArmModel arm = kinematics::librarian_arm_model();
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(7, 0.4);
  for (auto _ : state) {
    benchmark::DoNotOptimize(arm.forward(q, kinematics::frames::kTcp));
    benchmark::DoNotOptimize(arm.jacobian(q, kinematics::frames::kTcp));
  }
}
BENCHMARK(BM_ForwardKinematicsAndJacobian)->Unit(benchmark::kMicrosecond);

void BM_InverseKinematics(benchmark::State& state) {
  const kinematics::ArmModel arm = kinematics::librarian_arm_model();
  std::mt19937_64 rng(3);
  std::vector<Eigen::Isometry3d> targets;
  for (int i = 0; i < 64; ++i) {
    Eigen::VectorXd q(7);
    for (int j = 0; j < 7; ++j) q[j] = std::uniform_real_distribution<double>(-1.2, 1.2)(rng);
    targets.push_back(arm.forward(q, kinematics::frames::kTcp));
  }
  size_t next = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(kinematics::solve_ik(arm, targets[next++ % targets.size()], kinematics::frames::kTcp,
                                                  Eigen::VectorXd::Zero(7)));
  }
}
BENCHMARK(BM_InverseKinematics)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace librarian
