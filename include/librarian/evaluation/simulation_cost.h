#pragma once
/// @file
/// What an episode costs the simulator: physics steps, rendered frames, simulated and wall
/// time. Measured on the simulator's side, for the benchmarks' cost figures.

#include <nlohmann/json.hpp>

#include "librarian/sim/sim_backend.h"

namespace librarian::evaluation {

/// The simulator's work over a stretch of an episode.
struct SimulationCost {
  long physics_steps = 0;    ///< MuJoCo steps
  long rendered_frames = 0;  ///< images rendered (cameras and outside views)
  double simulated_s = 0.0;  ///< s of simulated time
  double wall_s = 0.0;       ///< s of wall time of this process
  double real_time_factor() const { return wall_s > 0.0 ? simulated_s / wall_s : 0.0; }
  SimulationCost& operator+=(const SimulationCost& other);
};

/// The session's counters now, and the wall clock (steady): the start of a stretch.
SimulationCost cost_so_far(const sim::SimSession& session);
/// The cost since `start` (from cost_so_far of the same session).
SimulationCost cost_since(const SimulationCost& start, const sim::SimSession& session);

/// {physics_steps, rendered_frames, simulated_s, wall_s, real_time_factor}.
nlohmann::json to_json(const SimulationCost& cost);

}  // namespace librarian::evaluation
