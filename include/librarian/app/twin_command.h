#pragma once
/// @file
/// `librarian twin`: the simulator standing in for the real robot on the LCM link, serving
/// exactly the channels the hardware-side processes serve (bridge/robot_server.h).

#include <functional>

#include <CLI/CLI.hpp>

namespace librarian::app {

std::function<int()> add_twin_command(CLI::App& app);

}  // namespace librarian::app
