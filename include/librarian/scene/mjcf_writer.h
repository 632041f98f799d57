#pragma once
/// @file
/// MJCF text for a scene, with the robot model included by file name.

#include <string>

#include "librarian/scene/scene_description.h"

namespace librarian::scene {

/// File name under which the world MJCF includes the robot's MJCF.
inline constexpr const char* kRobotModelFile = "librarian_robot.xml";

/// The world's MJCF: floor, lights, shelf and boxes, the off-screen buffer sized for the
/// cameras, and an <include> of kRobotModelFile. Deterministic: the same scene gives the same
/// text.
std::string world_mjcf(const SceneDescription& scene);

}  // namespace librarian::scene
