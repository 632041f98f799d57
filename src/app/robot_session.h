#pragma once
// the app's commands run the robot through this: its stopping sequence on every exit path

#include <utility>

#include "librarian/hal/robot.h"

namespace librarian::app {

struct RobotSession {
  explicit RobotSession(hal::Robot&& r) : robot(std::move(r)) {}
  ~RobotSession() { robot.stop(); }
  RobotSession(const RobotSession&) = delete;
  RobotSession& operator=(const RobotSession&) = delete;
  hal::Robot robot;
};

}  // namespace librarian::app
