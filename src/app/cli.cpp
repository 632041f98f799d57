#include "librarian/app/cli.h"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <charconv>
#include <cstdint>
#include <functional>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "librarian/app/batch_command.h"
#include "librarian/app/bench_command.h"
#include "librarian/app/fetch_command.h"
#include "librarian/app/grasp_command.h"
#include "librarian/app/lcc_command.h"
#include "librarian/app/read_command.h"
#include "librarian/app/render_command.h"
#include "librarian/app/report_command.h"
#include "librarian/app/scene_command.h"
#include "librarian/app/twin_command.h"
#include "librarian/app/vision_command.h"
#include "librarian/common/error.h"
#include "librarian/hal/status.h"
#include "librarian/sim/mujoco_messages.h"

namespace librarian::app {
namespace {

void set_up_logging(const std::string& level) {
  auto logger = std::make_shared<spdlog::logger>("librarian", std::make_shared<spdlog::sinks::stderr_color_sink_st>());
  logger->set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
  logger->set_level(spdlog::level::from_str(level));
  spdlog::set_default_logger(logger);
}

}  // namespace

SeedRange parse_seed_range(const std::string& text, const std::string& option) {
  const auto seed_of = [&](const std::string& part) {
    std::uint64_t value = 0;
    const auto [end, error] = std::from_chars(part.data(), part.data() + part.size(), value);
    if (part.empty() || error != std::errc() || end != part.data() + part.size() || value > (1ULL << 62)) {
      throw InputError(option + " '" + text + "': expected A..B or one seed, non-negative integers, e.g. 1..5");
    }
    return value;
  };
  const std::size_t dots = text.find("..");
  SeedRange range;
  if (dots == std::string::npos) {
    range.first = range.last = seed_of(text);
  } else {
    range.first = seed_of(text.substr(0, dots));
    range.last = seed_of(text.substr(dots + 2));
  }
  if (range.last < range.first) throw InputError(option + " '" + text + "': the last seed is below the first");
  return range;
}

int run_cli(int argc, const char* const* argv) {
  CLI::App app{
      "librarian: simulator and digital twin of the UJI librarian robot (PA-10 arm on a holonomic base, "
      "eye-in-hand stereo camera, wrist force/torque sensor, parallel-jaw gripper).\n"
      "Exit codes: 0 success, 1 runtime failure, 2 bad usage or bad input."};
  app.require_subcommand(1);
  // options of the program (--log-level) may also follow a subcommand's own
  app.fallthrough();
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "Logging threshold (messages go to stderr)")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  app.set_version_flag("--version", "librarian 0.1.0");

  // each subcommand and what runs it once parsing is done
  const std::vector<std::pair<std::string, std::function<int()>>> commands = {
      {"render", add_render_command(app)},
      {"lcc", add_lcc_command(app)},
      {"scene", add_scene_command(app)},
      {"read", add_read_command(app)},
      {"eval-vision", add_eval_vision_command(app)},
      {"calibrate-confidence", add_calibrate_confidence_command(app)},
      {"grasp", add_grasp_command(app)},
      {"calibrate-grasp", add_calibrate_grasp_command(app)},
      {"eval-grasp", add_eval_grasp_command(app)},
      {"twin", add_twin_command(app)},
      {"batch", add_batch_command(app)},
      {"merge", add_merge_command(app)},
      {"report", add_report_command(app)},
      {"bench", add_bench_command(app)},
      {"fetch", add_fetch_command(app)},
  };

  try {
    app.parse(argc, argv);
    set_up_logging(log_level);
    sim::route_mujoco_messages_to_log();
    for (const auto& [name, run] : commands) {
      if (app.got_subcommand(name)) return run();
    }
    return kBadInput;
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kBadInput;
  } catch (const InputError& e) {
    std::cerr << "error: " << e.what() << std::endl;
    return kBadInput;
  } catch (const hal::SetupError& e) {
    std::cerr << "error: robot setup failed: " << e.what() << std::endl;
    return kRuntimeFailure;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << std::endl;
    return kRuntimeFailure;
  }
}

}  // namespace librarian::app
