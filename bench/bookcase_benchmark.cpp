// Cost of a full UJI bookcase (3 modules x 7 shelves, every book free): generating it from a
// seed, loading it in MuJoCo, making a run's data, stepping its physics (every book awake, and
// asleep as a run has them) and a whole grasp episode on it.

#include <benchmark/benchmark.h>

#include <chrono>

#include "librarian/app/common_options.h"
#include "librarian/evaluation/grasp_benchmark.h"
#include "librarian/sim/sim_backend.h"

namespace librarian {
namespace {

scene::SceneDescription full_bookcase() { return scene::load_scene_file(LIBRARIAN_SOURCE_DIR "/scenes/bookcase.yaml"); }

void BM_GenerateFullBookcase(benchmark::State& state) {
  const scene::SceneDescription scene = full_bookcase();
  std::size_t books = 0;
  for (auto _ : state) {
    const scene::World world = scene::build_world(scene, 1);
    books = world.library.books.size();
    benchmark::DoNotOptimize(world.mjcf.data());
  }
  state.counters["books"] = static_cast<double>(books);
}
BENCHMARK(BM_GenerateFullBookcase)->Unit(benchmark::kMillisecond)->Iterations(3);

// the model alone (mj_loadXML from memory): what "loads in MuJoCo" costs
void BM_LoadFullBookcase(benchmark::State& state) {
  const scene::World world = scene::build_world(full_bookcase(), 1);
  for (auto _ : state) benchmark::DoNotOptimize(sim::load_world_model(world, "bookcase"));
}
BENCHMARK(BM_LoadFullBookcase)->Unit(benchmark::kMillisecond)->Iterations(3);

// a run's mjData: MuJoCo 2.2.2 sizes it with njmax x njmax, which grows with the free books
void BM_MakeDataFullBookcase(benchmark::State& state) {
  const auto model = sim::load_world_model(scene::build_world(full_bookcase(), 1), "bookcase");
  for (auto _ : state) {
    sim::Data data(model);
    benchmark::DoNotOptimize(data.get());
  }
  state.counters["njmax"] = model->get()->njmax;
}
BENCHMARK(BM_MakeDataFullBookcase)->Unit(benchmark::kMillisecond)->Iterations(3);

// every book awake from the start (physics.sleep false), stepped as MuJoCo alone would
void BM_StepFullBookcase(benchmark::State& state) {
  scene::SceneDescription scene = full_bookcase();
  scene.physics.sleep = false;
  const auto model = sim::load_scene_model(scene, 1);
  sim::Data data(model);
  while (data->time < 0.5) mj_step(model->get(), data.get());  // settled, in contact
  for (auto _ : state) mj_step(model->get(), data.get());
  state.counters["contacts"] = data->ncon;
  state.counters["realtime_factor"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * model->get()->opt.timestep, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_StepFullBookcase)->Unit(benchmark::kMillisecond)->Iterations(500);

// the same bookcase as a run steps it: its books asleep until touched, the arm moving
void BM_StepFullBookcaseAsleep(benchmark::State& state) {
  const scene::SceneDescription scene = full_bookcase();
  sim::RobotWorld world(sim::load_scene_model(scene, 1));
  world.set_start(Eigen::Vector3d::Zero(), Eigen::Map<const Eigen::VectorXd>(scene.robot.arm.data(), 7), 0.02);
  Eigen::VectorXd velocity = Eigen::VectorXd::Zero(7);
  velocity[0] = 0.05;
  world.command_arm_velocity(velocity);
  for (auto _ : state) world.advance(world.timestep());
  state.counters["asleep"] = world.asleep_books();
  state.counters["realtime_factor"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * world.timestep(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_StepFullBookcaseAsleep)->Unit(benchmark::kMillisecond)->Iterations(1000);

// one refereed grasp (seed: the benchmark's argument) on a whole bookcase: the episode
// (reading view, identification, reach, nails, extraction, weighing; physics, rendering and
// vision) against the simulated time it covers. The set-up (generating and loading the scene,
// placing the robot) is reported apart
void measure_grasp_episode(benchmark::State& state, const std::string& scene_file) {
  using Clock = std::chrono::steady_clock;
  const evaluation::RobotMaker sim = app::robot_maker(app::DriverOptions{}, "");
  std::shared_ptr<sim::SimSession> session;
  Clock::time_point made;
  const evaluation::RobotMaker timed = [&](const evaluation::RobotRequest& request) {
    hal::Robot robot = sim(request);
    session = sim::find_session(robot);
    made = Clock::now();
    return robot;
  };
  evaluation::RefereedGraspOptions options;
  options.scene = LIBRARIAN_SOURCE_DIR "/" + scene_file;
  options.seed = static_cast<std::uint64_t>(state.range(0));
  options.book = evaluation::benchmark_books(options.scene, options.seed, 1).at(0);
  double episode_wall = 0.0, simulated = 0.0, setup_wall = 0.0;
  evaluation::GraspReport report;
  for (auto _ : state) {
    const Clock::time_point start = Clock::now();
    report = evaluation::run_refereed_grasp(timed, options);
    episode_wall = std::chrono::duration<double>(Clock::now() - made).count();
    setup_wall = std::chrono::duration<double>(made - start).count();
    simulated = session->world().time();
  }
  state.counters["simulated_s"] = simulated;
  state.counters["episode_wall_s"] = episode_wall;
  state.counters["setup_wall_s"] = setup_wall;
  state.counters["realtime_factor"] = simulated / episode_wall;
  state.counters["asleep_at_end"] = session->world().asleep_books();
  state.counters["held"] = report.success ? 1 : 0;
  state.counters["welded_touched"] = static_cast<double>(report.welded_books_touched.size());
}

// scenes/default.yaml: a UJI bookcase of 399 books, those within 0.5 m of the view free
void BM_GraspEpisodeDefaultScene(benchmark::State& state) { measure_grasp_episode(state, "scenes/default.yaml"); }
BENCHMARK(BM_GraspEpisodeDefaultScene)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

// scenes/bookcase.yaml: the same bookcase with every book free
void BM_GraspEpisodeEveryBookFree(benchmark::State& state) { measure_grasp_episode(state, "scenes/bookcase.yaml"); }
BENCHMARK(BM_GraspEpisodeEveryBookFree)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace
}  // namespace librarian

BENCHMARK_MAIN();
