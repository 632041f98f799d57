#pragma once
/// @file
/// The LCM channels between the robot's hardware-side processes (or the twin) and the
/// clients that drive them, and the rates they are published at (docs/messages.md). The
/// message types are lcm/*.lcm, turned into C++ (librarian_msgs::*) by lcm-gen at build time.

#include <string_view>

namespace librarian::messages {

/// A channel: its name, and how often its publisher sends (Hz; 0: on change only).
struct Channel {
  std::string_view name;
  double rate = 0.0;
};

inline constexpr Channel kArmStatus{"LIBRARIAN_ARM_STATUS", 500.0};            ///< arm_status_t, from the arm
inline constexpr Channel kArmCommand{"LIBRARIAN_ARM_COMMAND", 500.0};          ///< arm_command_t, to the arm
inline constexpr Channel kBaseOdometry{"LIBRARIAN_BASE_ODOMETRY", 100.0};      ///< base_odometry_t, from the base
inline constexpr Channel kBaseTwist{"LIBRARIAN_BASE_TWIST", 100.0};            ///< base_twist_t, to the base
inline constexpr Channel kLaserScan{"LIBRARIAN_LASER_SCAN", 10.0};             ///< laser_scan_t, from the base
inline constexpr Channel kGripperStatus{"LIBRARIAN_GRIPPER_STATUS", 100.0};    ///< gripper_status_t
inline constexpr Channel kGripperCommand{"LIBRARIAN_GRIPPER_COMMAND", 100.0};  ///< gripper_command_t
inline constexpr Channel kWrench{"LIBRARIAN_WRENCH", 500.0};                   ///< wrench_t, from the wrist
inline constexpr Channel kStereo{"LIBRARIAN_STEREO", 25.0};  ///< stereo_image_t (7.5 Hz at the full read-out)
inline constexpr Channel kEmergencyStop{"LIBRARIAN_EMERGENCY_STOP", 10.0};  ///< emergency_stop_t, from anyone
inline constexpr Channel kCameraTrigger{"LIBRARIAN_CAMERA_TRIGGER", 25.0};  ///< camera_trigger_t, to the cameras
inline constexpr Channel kCameraInfo{"LIBRARIAN_CAMERA_INFO", 5.0};         ///< camera_info_t, from the cameras
/// step_request_t, from a client to a lockstep twin, once a control cycle
inline constexpr Channel kStepRequest{"LIBRARIAN_STEP_REQUEST", 500.0};

/// The LCM provider of a robot and its clients on one machine: UDP multicast that never
/// leaves it (ttl 0), with a 4 MiB receive buffer for the stereo pairs (up to 3.7 MB at the
/// full read-out; the kernel's net.core.rmem_max must allow it).
inline constexpr std::string_view kLoopbackProvider = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304";

}  // namespace librarian::messages
