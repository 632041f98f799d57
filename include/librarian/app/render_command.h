#pragma once
/// @file
/// `librarian render`: the robot's stereo view of a scene, to PNG files.

#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "librarian/app/common_options.h"

namespace librarian::app {

struct RenderOptions {
  SceneOptions scene;    ///< the scene, its seed and the GL backend
  DriverOptions driver;  ///< the robot
  std::filesystem::path out;
  /// Also grab the same view at the camera's full read-out (hal::Readout::full).
  bool stills = false;
};

/// What one render wrote.
struct RenderReport {
  std::filesystem::path left;
  std::filesystem::path right;
  std::filesystem::path calibration;
  /// With RenderOptions::stills: the full read-out's images and calibration.
  std::optional<std::filesystem::path> left_still, right_still, still_calibration;
  double robot_time = 0.0;  ///< s of robot time from start to capture
};

/// Starts the robot from the backend registry, moves the camera to the scene's view through
/// the hardware interfaces, grabs the pair and writes left.png, right.png, calibration.json;
/// with `stills`, also left_still.png, right_still.png and calibration_still.json.
/// @throws InputError for bad input, RuntimeError or hal::SetupError for failures.
RenderReport render_stereo_view(const RenderOptions& options);

/// Adds the subcommand and returns what runs it once the command line is parsed.
std::function<int()> add_render_command(CLI::App& app);

}  // namespace librarian::app
