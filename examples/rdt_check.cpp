// rdt_check: checks the link to a network force/torque sensor (ATI's RDT) before anything
// relies on it, as a deployment does before it enables motion. It starts the sensor's
// stream, reads it for a while as the control loop would (every millisecond), and prints
// the rate, the mean wrench and what the link carried.
//
//   build/examples/rdt_check --address 192.168.1.1 [--port 49152] [--seconds 1]
//       [--counts-per-force 1000000] [--counts-per-torque 1000000] [--bias]
//
// Exit 0: the link held; 1: no record, a lost link or a device fault; 2: bad arguments.
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <thread>

#include "librarian/common/error.h"
#include "librarian/drivers/rdt_force_torque_sensor.h"

namespace {

using namespace librarian;
using Clock = std::chrono::steady_clock;

// reads for `seconds`; the time of the first failed read, if any
std::optional<double> read_for(drivers::RdtForceTorqueSensor& sensor, double seconds, Eigen::Vector3d& force,
                               Eigen::Vector3d& torque, int& reads) {
  const auto start = Clock::now();
  force.setZero();
  torque.setZero();
  for (double t = 0.0; t < seconds; t = std::chrono::duration<double>(Clock::now() - start).count()) {
    if (sensor.read(hal::Time(t), hal::Duration(0.001)) != hal::ReturnStatus::ok) return t;
    force += sensor.wrench().force;
    torque += sensor.wrench().torque;
    ++reads;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  if (reads > 0) {
    force /= reads;
    torque /= reads;
  }
  return std::nullopt;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Checks the link to a network force/torque sensor (ATI RDT) before anything relies on it"};
  drivers::RdtSensorConfig config;
  double seconds = 1.0;
  app.add_option("--address", config.address, "The sensor's IPv4 address")->required();
  app.add_option("--port", config.port, "Its RDT port")->capture_default_str();
  app.add_option("--seconds", seconds, "How long to read, s")->check(CLI::Range(0.01, 60.0))->capture_default_str();
  app.add_option("--counts-per-force", config.counts_per_unit.force, "The calibration's counts per N")
      ->capture_default_str();
  app.add_option("--counts-per-torque", config.counts_per_unit.torque, "The calibration's counts per N m")
      ->capture_default_str();
  bool bias = false;
  app.add_flag("--bias", bias, "Bias the sensor first (the hand still, carrying nothing)");
  CLI11_PARSE(app, argc, argv);
  config.bias_on_activate = bias;
  try {
    drivers::RdtForceTorqueSensor sensor("wrist sensor", config);
    sensor.configure();
    sensor.activate();
    Eigen::Vector3d force, torque;
    int reads = 0;
    const std::optional<double> failed = read_for(sensor, seconds, force, torque, reads);
    const drivers::RdtLinkCounts c = sensor.counts();
    sensor.deactivate();
    const std::string counts =
        fmt::format("{} records, {} malformed, {} stale, {} with a fault", c.records, c.malformed, c.stale, c.faults);
    if (failed) {
      std::fprintf(stderr, "rdt_check: the link to %s:%u failed %.3f s in (%s; status 0x%08x)\n",
                   config.address.c_str(), static_cast<unsigned>(config.port), *failed, counts.c_str(),
                   sensor.status());
      return 1;
    }
    std::printf("rdt_check: %s:%u held for %.2f s: %s (%.0f Hz)\n", config.address.c_str(),
                static_cast<unsigned>(config.port), seconds, counts.c_str(), c.records / seconds);
    std::printf("mean force %.4f %.4f %.4f N, torque %.4f %.4f %.4f N m\n", force.x(), force.y(), force.z(), torque.x(),
                torque.y(), torque.z());
    return 0;
  } catch (const InputError& e) {
    std::fprintf(stderr, "rdt_check: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rdt_check: %s\n", e.what());
    return 1;
  }
}
