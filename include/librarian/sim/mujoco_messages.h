#pragma once
/// @file
/// Where MuJoCo's own warnings and errors go in a program.

namespace librarian::sim {

/// Sends MuJoCo warnings to the log (stderr) and turns MuJoCo errors into RuntimeError,
/// instead of MuJoCo's defaults (print to stdout, write MUJOCO_LOG.TXT in the current folder,
/// wait for Enter and exit). MuJoCo's hooks are process-wide, so a program calls this once
/// at start-up; the tests install their own hooks instead.
void route_mujoco_messages_to_log();

}  // namespace librarian::sim
