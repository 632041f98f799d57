#pragma once
/// @file
/// Files built into the program, so that it runs without its source tree: the robot models
/// and the default scene. The build embeds them from models/ and scenes/.

#include <string_view>

namespace librarian::resources {

/// models/librarian_robot.xml, the robot's MJCF.
std::string_view robot_mjcf();
/// models/pa10.urdf, the arm's kinematic description.
std::string_view arm_urdf();
/// scenes/default.yaml.
std::string_view default_scene_yaml();

}  // namespace librarian::resources
