#pragma once
/// @file
/// A network force/torque sensor over ATI's RDT protocol (drivers/rdt_protocol.h), behind
/// the wrist sensor's interface (hal::ForceTorqueSensor): what a hardware-side process of a
/// deployment reads the real wrist with.

#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "librarian/drivers/rdt_protocol.h"
#include "librarian/hal/force_torque_sensor.h"

namespace librarian::drivers {

/// Where the sensor is and how to read it.
struct RdtSensorConfig {
  /// The sensor's IPv4 address, dotted (ATI's factory default is 192.168.1.1).
  std::string address = "192.168.1.1";
  std::uint16_t port = rdt::kDefaultPort;  ///< UDP port. Range: > 0.
  rdt::CountsPerUnit counts_per_unit;      ///< from the sensor's calibration
  /// s of the robot's clock with no fresh record after which read() reports the link lost.
  /// Range: > 0 (the sensor streams at 100-7000 Hz; a few of its periods is enough).
  double link_timeout = 0.02;
  /// s of wall time activate() waits for the first record before it gives up. Range: > 0.
  double first_record_timeout = 1.0;
  /// Ask the sensor to bias itself (zero its readings) when activated: the hand must then be
  /// still and carry nothing.
  bool bias_on_activate = true;
  /// The calibration's measuring range: |force| in N and |torque| in N m. Range: both > 0.
  Eigen::Vector2d range{660.0, 60.0};
};

/// What the link carried since configure().
struct RdtLinkCounts {
  std::uint64_t datagrams = 0;  ///< every datagram received
  std::uint64_t records = 0;    ///< records taken: well formed and newer than the last
  std::uint64_t malformed = 0;  ///< not a record (wrong size): dropped
  std::uint64_t stale = 0;      ///< a record not newer than the last taken (late, repeated, reordered): dropped
  std::uint64_t faults = 0;     ///< records taken with a status word other than 0
};

/// The sensor on its link. read() takes every datagram waiting, keeps the newest record and
/// reports `error` (never throws) when the link is lost (no fresh record within
/// link_timeout) or the newest record carries a fault. Malformed and stale datagrams are
/// counted and never used.
class RdtForceTorqueSensor final : public hal::ForceTorqueSensor {
 public:
  /// @throws InputError naming the field of `config` out of range.
  RdtForceTorqueSensor(std::string name, RdtSensorConfig config);
  ~RdtForceTorqueSensor() override;

  const hal::Wrench& wrench() const override { return wrench_; }
  Eigen::Vector2d range() const override { return config_.range; }

  const RdtLinkCounts& counts() const { return counts_; }
  /// The status word of the newest record taken (0: healthy).
  std::uint32_t status() const { return status_; }

 protected:
  /// Opens the UDP socket toward the sensor. @throws SetupError when the socket cannot be
  /// opened.
  void on_configure() override;
  /// Biases (when asked) and starts the stream. @throws SetupError when no record comes
  /// within first_record_timeout.
  void on_activate() override;
  /// Stops the stream.
  void on_deactivate() override;
  hal::ReturnStatus on_read(hal::Time now, hal::Duration period) override;
  hal::ReturnStatus on_write(hal::Time, hal::Duration) override { return hal::ReturnStatus::ok; }

 private:
  bool send(rdt::Command command);
  // takes every datagram waiting; true when a fresh record was taken
  bool drain();
  void take(const rdt::Record& record);

  RdtSensorConfig config_;
  int socket_ = -1;
  hal::Wrench wrench_;
  RdtLinkCounts counts_;
  std::uint32_t status_ = 0;
  std::uint32_t last_sequence_ = 0;
  bool has_record_ = false;
  hal::Time last_fresh_{0.0};
  bool fresh_pending_ = false;  // a record taken outside read() (at activation), not yet stamped
};

}  // namespace librarian::drivers
