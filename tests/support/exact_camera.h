#pragma once
// Scenes whose camera is exact, for the checks that compare rendering with calibration, and
// for regression checks of one view that the camera's noise would make another view.

#include <filesystem>
#include <fstream>
#include <string>

#include "support/paths.h"

namespace librarian::testing {

/// The key that makes a scene's simulated camera exact: no calibration error, noise or blur.
inline constexpr const char* kExactCameraErrors =
    "  errors: {focal: 0, principal_point: 0, disparity: 0, hand_eye_position: 0, hand_eye_rotation: 0, noise: 0,"
    " blur: 0}\n";

/// Scene YAML `yaml` with its camera made exact: the errors key added under its top-level
/// `camera:` line, or a camera key with it when there is none.
inline std::string with_exact_camera(std::string yaml) {
  const std::string key = "\ncamera:\n";
  const std::size_t at = ("\n" + yaml).find(key);
  if (at == std::string::npos) return "camera:\n" + std::string(kExactCameraErrors) + yaml;
  yaml.insert(at + key.size() - 1, kExactCameraErrors);
  return yaml;
}

/// The scene file `scene` of the source tree (scenes/...) with its camera exact, written into
/// `dir`; a library file it names relative to itself is named by its absolute path.
inline std::filesystem::path exact_camera_scene(const TempDir& dir, const std::filesystem::path& scene) {
  std::string yaml = with_exact_camera(read_file(source_dir() / scene));
  const std::string relative = "library: ../libraries/";
  if (const std::size_t at = yaml.find(relative); at != std::string::npos)
    yaml.replace(at, relative.size(), "library: " + (source_dir() / "scenes/libraries").string() + "/");
  const std::filesystem::path file = dir.path() / scene.filename();
  std::ofstream(file) << yaml;
  return file;
}

}  // namespace librarian::testing
