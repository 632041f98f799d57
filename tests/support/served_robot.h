#pragma once
// A robot served on the LCM link from a thread of the test, and a provider and channel prefix
// of the test's own: tests running side by side share the multicast group, not channels.

#include <atomic>
#include <string>
#include <thread>

#include "librarian/bridge/lcm_robot.h"
#include "librarian/bridge/robot_server.h"
#include "librarian/messages/channels.h"
#include "support/test_provider.h"

namespace librarian::testing {

/// Serves `robot` (started) from a thread until destroyed; report() once stopped.
class ServedRobot {
 public:
  ServedRobot(hal::Robot& robot, bridge::RobotServerOptions options)
      : prefix_(options.channel_prefix),
        provider_(options.provider),
        laser_(robot.laser != nullptr),
        server_(robot, std::move(options)) {
    thread_ = std::thread([this] { report_ = server_.serve(stop_); });
  }
  ~ServedRobot() { stop(); }
  ServedRobot(const ServedRobot&) = delete;
  ServedRobot& operator=(const ServedRobot&) = delete;

  /// Ends serving (the link goes quiet) and waits for the server.
  const bridge::ServeReport& stop() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
    return report_;
  }
  const std::string& prefix() const { return prefix_; }

  /// The options of a client of this server, with `link_timeout` (s).
  bridge::LcmRobotOptions client_options(double link_timeout = 1.0) const {
    bridge::LcmRobotOptions o;
    o.channel_prefix = prefix_;
    o.provider = provider_;
    o.link_timeout = link_timeout;
    o.connect_timeout = 5.0;
    o.laser = laser_;
    return o;
  }

 private:
  std::string prefix_;
  std::string provider_;
  bool laser_;
  bridge::RobotServer server_;
  std::atomic<bool> stop_{false};
  bridge::ServeReport report_;
  std::thread thread_;
};

}  // namespace librarian::testing
