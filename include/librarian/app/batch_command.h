#pragma once
/// @file
/// `librarian batch` and `librarian merge`: many episodes without a screen, each in its own
/// process, their results appended to a JSONL file that survives a kill; and the joining of
/// the shards of one batch run on several machines.

#include <functional>

#include <CLI/CLI.hpp>

namespace librarian::app {

std::function<int()> add_batch_command(CLI::App& app);
std::function<int()> add_merge_command(CLI::App& app);

}  // namespace librarian::app
