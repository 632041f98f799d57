#include "librarian/app/common_options.h"

#include "librarian/bridge/lcm_robot.h"
#include "librarian/common/error.h"
#include "librarian/common/yaml_fields.h"
#include "librarian/sim/sim_backend.h"

namespace librarian::app {
namespace {

std::string registered_names() {
  std::string names;
  for (const std::string& name : robot_backends().names()) names += (names.empty() ? "" : ", ") + name;
  return names;
}

// the --robot-config file's mapping, or an empty one
YAML::Node robot_config(const std::string& file) {
  if (file.empty()) return YAML::Node(YAML::NodeType::Map);
  const YamlFields fields = YamlFields::load_file(file);
  if (!fields.node().IsMap())
    throw InputError(file + ": a robot configuration must be a YAML mapping of the backend's keys");
  for (const char* key : {"scene", "seed"}) {
    if (fields.has(key))
      fields.fail(key, std::string("give the ") + key + " with --" + key + ", not in the robot configuration");
  }
  if (fields.has("physics_centre")) {
    fields.fail("physics_centre", "give it in the scene (physics.centre), not in the robot configuration");
  }
  return fields.node();
}

}  // namespace

std::optional<std::filesystem::path> SceneOptions::scene_file() const {
  if (scene.empty()) return std::nullopt;
  return std::filesystem::path(scene);
}

void add_scene_options(CLI::App& command, SceneOptions& options, bool scene, bool seed, bool gl) {
  if (scene)
    command.add_option("--scene", options.scene,
                       "Scene YAML file (default: the built-in default scene, scenes/default.yaml)");
  if (seed) {
    command
        .add_option("--seed", options.seed,
                    "Seed of the scene's procedural books; the same seed gives the same scene (default 1)")
        ->check(CLI::Range(0, 2147483647));
  }
  if (gl) {
    command
        .add_option("--gl", options.gl,
                    "Off-screen GL backend: osmesa (CPU) or egl (GPU); default: $LIBRARIAN_GL or osmesa")
        ->check(CLI::IsMember({"osmesa", "egl"}));
  }
}

void add_driver_options(CLI::App& command, DriverOptions& options) {
  command
      .add_option("--driver", options.driver,
                  "Robot backend, chosen at run time (registered: " + registered_names() + "; default sim)")
      ->check(CLI::Validator(
          [](std::string& name) {
            return robot_backends().has(name)
                       ? std::string()
                       : "'" + name + "' is not a registered robot backend (registered: " + registered_names() + ")";
          },
          "BACKEND"));
  command
      .add_option("--robot-config", options.robot_config,
                  "YAML file with the backend's configuration (sim: gl; lcm: provider, channel_prefix, timeouts, "
                  "devices: docs/deployment.md); default: the backend's own defaults")
      ->check(CLI::ExistingFile);
}

const hal::BackendRegistry& robot_backends() {
  static const hal::BackendRegistry registry = [] {
    hal::BackendRegistry r;
    sim::register_sim_backend(r);
    bridge::register_lcm_backend(r);
    return r;
  }();
  return registry;
}

evaluation::RobotMaker robot_maker(const DriverOptions& driver, const std::string& gl) {
  const YAML::Node base = robot_config(driver.robot_config);
  return [base, driver, gl](const evaluation::RobotRequest& request) {
    YAML::Node config = YAML::Clone(base);
    if (driver.driver == "sim") {
      if (request.scene) config["scene"] = request.scene->string();
      config["seed"] = request.seed;
      if (!gl.empty()) config["gl"] = gl;
      if (request.physics_centre) {
        YAML::Node centre(YAML::NodeType::Sequence);
        for (const double x : *request.physics_centre) centre.push_back(x);
        config["physics_centre"] = centre;
      }
    }
    return robot_backends().create(driver.driver, config, driver.robot_config);
  };
}

}  // namespace librarian::app
