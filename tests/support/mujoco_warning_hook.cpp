// MuJoCo's warnings recorded by the warning guard, in every test that links the simulator:
// installed when the test program loads
#include <mujoco/mujoco.h>

#include <string>

#include "support/warning_guard.h"

namespace {

void on_mujoco_warning(const char* message) { librarian::testing::record_warning(std::string("MuJoCo: ") + message); }

const bool installed = [] {
  mju_user_warning = on_mujoco_warning;
  return true;
}();

}  // namespace
