#pragma once
/// @file
/// `librarian read`: the vision pipeline on one image (and the plane on a stereo pair), or
/// tracking over an ordered image sequence.

#include <functional>

#include <CLI/CLI.hpp>

namespace librarian::app {

std::function<int()> add_read_command(CLI::App& app);

}  // namespace librarian::app
