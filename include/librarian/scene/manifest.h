#pragma once
/// @file
/// The ground truth of a generated scene as JSON (manifest.json): for the evaluation code,
/// never for perception, search or control.

#include <cstdint>
#include <nlohmann/json.hpp>

#include "librarian/scene/mjcf_writer.h"

namespace librarian::scene {

/// {"scene", "seed", "bookcases": [{"id", "first_call_number"}], "books": [{"id",
/// "call_number", "title", "author", "bookcase", "module", "shelf", "slot", "pose":
/// {"position", "quaternion" (w x y z)}, "size" (width, depth, height), "label_corners" (A, B,
/// C, D in the world frame), "label_size", "font", "label_brightness", "dynamic", "flags":
/// {"misplaced", "tilted", "pressed", "faded_label", "missing"}}]}. Lengths in metres.
nlohmann::json manifest_json(const SceneDescription& scene, const World& world, std::uint64_t seed);

}  // namespace librarian::scene
