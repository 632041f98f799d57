#pragma once
/// @file
/// The options the commands share, defined once: the scene and its seed, the GL backend,
/// and the robot's driver with its configuration. (--log-level belongs to the program and
/// may follow any subcommand.)

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "librarian/evaluation/grasp_benchmark.h"
#include "librarian/hal/robot.h"

namespace librarian::app {

/// Which scene, which of its procedural variants, and how it is rendered.
struct SceneOptions {
  std::string scene;       ///< a scene YAML file; empty: the built-in default scene
  std::uint64_t seed = 1;  ///< of the scene's procedural books, in [0, 2^31 - 1]
  std::string gl;          ///< osmesa or egl; empty: $LIBRARIAN_GL, else osmesa
  std::optional<std::filesystem::path> scene_file() const;
};

/// Adds --scene (unless `scene` is false), --seed (unless `seed` is false) and --gl (unless
/// `gl` is false) to `command`.
void add_scene_options(CLI::App& command, SceneOptions& options, bool scene = true, bool seed = true, bool gl = true);

/// The robot a command drives.
struct DriverOptions {
  std::string driver = "sim";  ///< a registered backend (robot_backends().names())
  std::string robot_config;    ///< a YAML file of the backend's configuration; empty: its defaults
};

/// Adds --driver (checked against the registered backends: an unknown one is a usage error,
/// exit 2, listing them) and --robot-config to `command`.
void add_driver_options(CLI::App& command, DriverOptions& options);

/// Every backend this program links, by name: "sim" and "lcm".
const hal::BackendRegistry& robot_backends();

/// Makes robots of `driver` for a scene and seed: the backend's configuration from the
/// --robot-config file, with the command line's scene, seed and GL backend for the simulator.
/// The file's `scene` and `seed` would contradict the command line, so they are refused
/// there. @throws InputError naming the file for a bad configuration.
evaluation::RobotMaker robot_maker(const DriverOptions& driver, const std::string& gl);

}  // namespace librarian::app
