#pragma once
/// @file
/// `librarian fetch`: a book requested by title or call number, found, taken out and brought
/// (tasks/fetch_task.h), set up and scored by its referee in the simulator.

#include <functional>

#include <CLI/CLI.hpp>

namespace librarian::app {

std::function<int()> add_fetch_command(CLI::App& app);

}  // namespace librarian::app
