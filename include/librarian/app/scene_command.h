#pragma once
/// @file
/// `librarian scene`: generate a scene to files that MuJoCo's own tools load.

#include <cstdint>
#include <filesystem>
#include <functional>

#include <CLI/CLI.hpp>

namespace librarian::app {

struct SceneReport {
  std::filesystem::path mjcf;
  std::filesystem::path manifest;
  std::size_t books = 0;
  std::size_t atlas_pages = 0;
  double generation_seconds = 0.0;
};

/// Writes DIR/scene.xml, DIR/librarian_robot.xml, DIR/labels<N>.png and DIR/manifest.json for
/// `scene_file` (empty: the built-in default scene) and `seed`. The set is written whole or
/// not at all. @throws InputError for bad input, RuntimeError when files cannot be written.
SceneReport generate_scene(const std::filesystem::path& scene_file, std::uint64_t seed,
                           const std::filesystem::path& out);

std::function<int()> add_scene_command(CLI::App& app);

}  // namespace librarian::app
