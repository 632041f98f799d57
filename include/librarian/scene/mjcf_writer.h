#pragma once
/// @file
/// MJCF text for a scene, with the robot model included by file name, and the asset files
/// (label atlases) it refers to.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "librarian/scene/procedural_library.h"
#include "librarian/scene/scene_description.h"

namespace librarian::scene {

/// File name under which the world MJCF includes the robot's MJCF.
inline constexpr const char* kRobotModelFile = "librarian_robot.xml";

/// A generated world: its MJCF, the files it loads (name -> bytes, PNG label atlases), and
/// the ground truth of the books in it.
struct World {
  std::string mjcf;
  std::vector<std::pair<std::string, std::string>> files;
  GeneratedLibrary library;
};

/// m: how far MuJoCo's soft contacts (the robot model's solver settings) sink an upright book
/// at rest into its board. In a scene with free books asleep, welded books are written that far
/// down, so that they stand where sleeping ones are held (the tests check the figure against
/// sim::BookSleep::measure_rest_sink) and which books are free does not move a pixel of the scene.
constexpr double kBookRestSink = 2.155e-4;

/// Builds the world of `scene`: floor, lights, the plain shelf and its boxes when there is
/// one, the library's bookcases filled with books drawn from `seed`, label art packed into
/// atlas pages, the off-screen buffer sized for the cameras, and an <include> of
/// kRobotModelFile. The same scene and seed give byte-identical output.
World build_world(const SceneDescription& scene, std::uint64_t seed);

/// The world's MJCF alone (build_world(scene, 0).mjcf).
std::string world_mjcf(const SceneDescription& scene);

}  // namespace librarian::scene
