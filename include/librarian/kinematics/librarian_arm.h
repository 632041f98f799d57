#pragma once
/// @file
/// The librarian robot's arm as a kinematic model, from the URDF built into the program.

#include "librarian/kinematics/arm_model.h"

namespace librarian::kinematics {

/// Frame names of the librarian arm (links of models/pa10.urdf).
namespace frames {
inline constexpr const char* kBase = "base_link";     ///< mobile base, on the floor
inline constexpr const char* kArmBase = "pa10_base";  ///< arm mount
inline constexpr const char* kFlange = "link7";
inline constexpr const char* kTcp = "tcp";        ///< tool centre point, the end effector
inline constexpr const char* kCamera = "camera";  ///< stereo head centre C
inline constexpr const char* kLeftOptical = "camera_left_optical";
inline constexpr const char* kRightOptical = "camera_right_optical";
inline constexpr const char* kWristSensor = "ft_frame";
}  // namespace frames

/// The PA-10 chain from the mobile base frame to the tcp, every tool frame included.
ArmModel librarian_arm_model();

}  // namespace librarian::kinematics
