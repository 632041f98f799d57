#include "librarian/sim/mujoco_messages.h"

#include <mujoco/mujoco.h>
#include <spdlog/spdlog.h>

#include "librarian/common/error.h"

namespace librarian::sim {
namespace {

void log_warning(const char* message) { spdlog::warn("MuJoCo: {}", message); }

[[noreturn]] void throw_error(const char* message) { throw RuntimeError(std::string("MuJoCo error: ") + message); }

}  // namespace

void route_mujoco_messages_to_log() {
  mju_user_warning = log_warning;
  mju_user_error = throw_error;
}

}  // namespace librarian::sim
