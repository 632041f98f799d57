#pragma once
/// @file
/// `librarian bench`: the regression benchmarks. Each suite file of a folder is a benchmark
/// (a batch suite, named by its file); the figures of its episodes are set beside a committed
/// baseline and the papers', and a drop that chance does not explain, or a time beyond its
/// tolerance, fails the command.

#include <functional>

#include <CLI/CLI.hpp>

namespace librarian::app {

std::function<int()> add_bench_command(CLI::App& app);

}  // namespace librarian::app
