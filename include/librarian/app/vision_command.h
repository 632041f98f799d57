#pragma once
/// @file
/// `librarian eval-vision`: the vision benchmark on simulated bookcases (evaluation/
/// vision_evaluation.h), printed as a table or JSON.

#include <functional>

#include <CLI/CLI.hpp>

namespace librarian::app {

std::function<int()> add_eval_vision_command(CLI::App& app);

}  // namespace librarian::app
