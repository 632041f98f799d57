#pragma once
/// @file
/// `librarian grasp`, `calibrate-grasp` and `eval-grasp`: one book grasped and extracted,
/// the offline learning of the servo's desired feature, and the grasp benchmark. They parse,
/// call the task (tasks/grasp_task.h) and its referee (evaluation/), and print.

#include <functional>

#include <CLI/CLI.hpp>

namespace librarian::app {

std::function<int()> add_grasp_command(CLI::App& app);
std::function<int()> add_calibrate_grasp_command(CLI::App& app);
std::function<int()> add_eval_grasp_command(CLI::App& app);

}  // namespace librarian::app
