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
  /// DIR/library.sqlite, for a scene with a library; empty otherwise.
  std::filesystem::path database;
  bool database_kept = false;  ///< it was there already, and was left as it was
};

/// Writes DIR/scene.xml, DIR/librarian_robot.xml, DIR/labels<N>.png, DIR/manifest.json and
/// DIR/catalog.tsv for `scene_file` (empty: the built-in default scene) and `seed`. The set is
/// written whole or not at all. For a scene with a library it also writes DIR/library.sqlite,
/// the library's database as its records have it (the catalog, every bookcase's first call
/// number: `fetch --database` on drivers other than sim), unless that file exists: it is the
/// robot's memory, updated by its searches, and is kept. @throws InputError for bad input,
/// RuntimeError when files cannot be written.
SceneReport generate_scene(const std::filesystem::path& scene_file, std::uint64_t seed,
                           const std::filesystem::path& out);

std::function<int()> add_scene_command(CLI::App& app);

}  // namespace librarian::app
