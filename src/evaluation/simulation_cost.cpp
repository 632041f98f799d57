#include "librarian/evaluation/simulation_cost.h"

#include <chrono>

namespace librarian::evaluation {

SimulationCost& SimulationCost::operator+=(const SimulationCost& other) {
  physics_steps += other.physics_steps;
  rendered_frames += other.rendered_frames;
  simulated_s += other.simulated_s;
  wall_s += other.wall_s;
  return *this;
}

SimulationCost cost_so_far(const sim::SimSession& session) {
  SimulationCost c;
  c.physics_steps = session.world().physics_steps();
  c.rendered_frames = session.renderer_if_made() ? session.renderer_if_made()->frames() : 0;
  c.simulated_s = session.world().time();
  c.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  return c;
}

SimulationCost cost_since(const SimulationCost& start, const sim::SimSession& session) {
  const SimulationCost now = cost_so_far(session);
  return {now.physics_steps - start.physics_steps, now.rendered_frames - start.rendered_frames,
          now.simulated_s - start.simulated_s, now.wall_s - start.wall_s};
}

nlohmann::json to_json(const SimulationCost& c) {
  return {{"physics_steps", c.physics_steps},
          {"rendered_frames", c.rendered_frames},
          {"simulated_s", c.simulated_s},
          {"wall_s", c.wall_s},
          {"real_time_factor", c.real_time_factor()}};
}

}  // namespace librarian::evaluation
