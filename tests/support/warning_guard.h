#pragma once
// Fails any test during which MuJoCo or the project's logger warned, as MuJoCo's own test
// fixture does. A test that expects a warning says so with AllowWarnings.

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace librarian::testing {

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

/// Installs the MuJoCo warning hook and the logger sink; registered by the test main.
class WarningGuard : public ::testing::EmptyTestEventListener {
 public:
  void OnTestStart(const ::testing::TestInfo& info) override;
  void OnTestEnd(const ::testing::TestInfo& info) override;
};

void install_warning_guard();

}  // namespace librarian::testing
