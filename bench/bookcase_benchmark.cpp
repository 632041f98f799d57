// Cost of a full UJI bookcase (3 modules x 7 shelves, every book free): generating it from a
// seed, loading it in MuJoCo, making a run's data and stepping its physics.

#include <benchmark/benchmark.h>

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

void BM_StepFullBookcase(benchmark::State& state) {
  const auto model = sim::load_scene_model(full_bookcase(), 1);
  sim::Data data(model);
  while (data->time < 0.5) mj_step(model->get(), data.get());  // settled, in contact
  for (auto _ : state) mj_step(model->get(), data.get());
  state.counters["contacts"] = data->ncon;
  state.counters["realtime_factor"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * model->get()->opt.timestep, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_StepFullBookcase)->Unit(benchmark::kMillisecond)->Iterations(500);

}  // namespace
}  // namespace librarian

BENCHMARK_MAIN();
