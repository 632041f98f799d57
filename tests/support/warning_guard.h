#pragma once
// Fails any test during which MuJoCo or the project's logger warned, as MuJoCo's own test
// fixture does. A test that expects a warning says so with AllowWarnings.

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace librarian::testing {

/// Records a warning (from the logger, or MuJoCo's hook in tests that link it); it fails the
/// current test unless AllowWarnings is alive.
void record_warning(const std::string& message);

/// Warnings seen since the current test started.
const std::vector<std::string>& warnings_seen();

/// While alive, warnings are recorded but do not fail the test.
class AllowWarnings {
 public:
  AllowWarnings();
  ~AllowWarnings();
  AllowWarnings(const AllowWarnings&) = delete;
  AllowWarnings& operator=(const AllowWarnings&) = delete;
};

/// Fails a test on any warning recorded during it; registered by the test main.
class WarningGuard : public ::testing::EmptyTestEventListener {
 public:
  void OnTestStart(const ::testing::TestInfo& info) override;
  void OnTestEnd(const ::testing::TestInfo& info) override;
};

/// Installs the logger's recording sink and the listener (MuJoCo's hook installs itself in
/// tests that link the simulator: support/mujoco_warning_hook.cpp).
void install_warning_guard();

}  // namespace librarian::testing
