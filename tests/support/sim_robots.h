#pragma once
// Robots of the sim backend for an evaluation's request, as the command line makes them.

#include <yaml-cpp/yaml.h>

#include "librarian/evaluation/grasp_benchmark.h"
#include "librarian/sim/sim_backend.h"

namespace librarian::testing {

/// The sim backend's robot for `request`: its scene, seed and physics centre.
inline hal::Robot make_sim_robot(const evaluation::RobotRequest& request) {
  hal::BackendRegistry registry;
  sim::register_sim_backend(registry);
  YAML::Node config(YAML::NodeType::Map);
  if (request.scene) config["scene"] = request.scene->string();
  config["seed"] = request.seed;
  if (request.physics_centre) {
    for (const double x : *request.physics_centre) config["physics_centre"].push_back(x);
  }
  return registry.create("sim", config);
}

}  // namespace librarian::testing
