#pragma once
/// @file
/// `librarian eval-vision`: the vision benchmark on simulated bookcases (evaluation/
/// vision_evaluation.h), printed as a table or JSON; `librarian calibrate-confidence`.

#include <functional>

#include <CLI/CLI.hpp>

namespace librarian::app {

std::function<int()> add_eval_vision_command(CLI::App& app);

/// `librarian calibrate-confidence`: fits the reading probability's model
/// (vision/reading_confidence.h) on readings written by `eval-vision --readings`, or checks
/// the built-in model on them.
std::function<int()> add_calibrate_confidence_command(CLI::App& app);

}  // namespace librarian::app
