#include "librarian/drivers/rdt_force_torque_sensor.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <utility>

#include "librarian/common/error.h"

namespace librarian::drivers {
namespace {

void require(bool ok, const std::string& field, const std::string& range) {
  if (!ok) throw InputError("RDT sensor config: " + field + " must be " + range);
}

void check(const RdtSensorConfig& c) {
  in_addr parsed{};
  require(inet_pton(AF_INET, c.address.c_str(), &parsed) == 1, "address",
          "a dotted IPv4 address (got '" + c.address + "')");
  require(c.port > 0, "port", "in [1, 65535]");
  require(c.counts_per_unit.force > 0.0 && std::isfinite(c.counts_per_unit.force), "counts_per_unit.force", "positive");
  require(c.counts_per_unit.torque > 0.0 && std::isfinite(c.counts_per_unit.torque), "counts_per_unit.torque",
          "positive");
  require(c.link_timeout > 0.0 && std::isfinite(c.link_timeout), "link_timeout", "positive (s)");
  require(c.first_record_timeout > 0.0 && std::isfinite(c.first_record_timeout), "first_record_timeout",
          "positive (s)");
  require(c.range.allFinite() && c.range.minCoeff() > 0.0, "range", "positive (N, N m)");
}

// a datagram's bytes: every datagram fits (MSG_TRUNC gives a longer one's true size)
constexpr std::size_t kReceiveBuffer = 2048;

}  // namespace

RdtForceTorqueSensor::RdtForceTorqueSensor(std::string name, RdtSensorConfig config)
    : hal::ForceTorqueSensor(std::move(name)), config_(std::move(config)) {
  check(config_);
}

RdtForceTorqueSensor::~RdtForceTorqueSensor() {
  if (socket_ < 0) return;
  if (state() == hal::LifecycleState::active) send(rdt::Command::stop_streaming);
  ::close(socket_);
}

void RdtForceTorqueSensor::on_configure() {
  const std::string where = config_.address + ":" + std::to_string(config_.port);
  if (socket_ < 0) socket_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (socket_ < 0) throw hal::SetupError(name() + ": cannot open a UDP socket: " + std::strerror(errno));
  sockaddr_in sensor{};
  sensor.sin_family = AF_INET;
  sensor.sin_port = htons(config_.port);
  inet_pton(AF_INET, config_.address.c_str(), &sensor.sin_addr);
  // connected: only the sensor's datagrams are received, and requests need no address
  if (::connect(socket_, reinterpret_cast<const sockaddr*>(&sensor), sizeof(sensor)) != 0) {
    throw hal::SetupError(name() + ": cannot address the sensor at " + where + ": " + std::strerror(errno));
  }
  counts_ = {};
  has_record_ = false;
}

void RdtForceTorqueSensor::on_activate() {
  const std::string where = config_.address + ":" + std::to_string(config_.port);
  // a port with nothing behind it refuses the next datagram (ECONNREFUSED)
  if (config_.bias_on_activate && !send(rdt::Command::set_software_bias)) {
    throw hal::SetupError(name() + ": no record from the sensor at " + where +
                          ": the bias request failed: " + std::strerror(errno));
  }
  if (!send(rdt::Command::start_realtime)) {
    throw hal::SetupError(name() + ": no record from the sensor at " + where +
                          ": the start request failed: " + std::strerror(errno));
  }
  // the link is checked before anything relies on it: the first record must come
  using clock = std::chrono::steady_clock;
  const auto until = clock::now() + std::chrono::duration<double>(config_.first_record_timeout);
  for (auto now = clock::now(); now < until; now = clock::now()) {
    pollfd waiting{socket_, POLLIN, 0};
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - now).count();
    if (::poll(&waiting, 1, static_cast<int>(left) + 1) > 0 && drain()) {
      fresh_pending_ = true;
      return;
    }
  }
  send(rdt::Command::stop_streaming);
  throw hal::SetupError(name() + ": no record from the sensor at " + where + " within " +
                        std::to_string(config_.first_record_timeout) + " s of the start request");
}

void RdtForceTorqueSensor::on_deactivate() {
  if (socket_ >= 0) send(rdt::Command::stop_streaming);
}

hal::ReturnStatus RdtForceTorqueSensor::on_read(hal::Time now, hal::Duration) {
  if (drain() || fresh_pending_) {
    last_fresh_ = now;
    wrench_.stamp = now;
    fresh_pending_ = false;
  }
  if (!has_record_ || (now - last_fresh_).count() > config_.link_timeout) return hal::ReturnStatus::error;
  return status_ == 0 ? hal::ReturnStatus::ok : hal::ReturnStatus::error;
}

bool RdtForceTorqueSensor::send(rdt::Command command) {
  const auto request = rdt::encode_request(command);
  return ::send(socket_, request.data(), request.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(request.size());
}

bool RdtForceTorqueSensor::drain() {
  bool fresh = false;
  std::array<std::uint8_t, kReceiveBuffer> buffer{};
  for (;;) {
    const ssize_t n = ::recv(socket_, buffer.data(), buffer.size(), MSG_DONTWAIT | MSG_TRUNC);
    if (n < 0) {
      if (errno == EINTR) continue;
      return fresh;  // nothing more waiting (or the sensor's port refused: the deadline tells)
    }
    ++counts_.datagrams;
    // a datagram longer than the buffer decodes as the buffer: the wrong size too
    const auto size = std::min(static_cast<std::size_t>(n), buffer.size());
    const rdt::Decoded d = rdt::decode_record(std::span<const std::uint8_t>(buffer.data(), size));
    if (!d.record) {
      ++counts_.malformed;
      continue;
    }
    if (has_record_ && !rdt::is_newer(d.record->rdt_sequence, last_sequence_)) {
      ++counts_.stale;
      continue;
    }
    take(*d.record);
    fresh = true;
  }
}

void RdtForceTorqueSensor::take(const rdt::Record& record) {
  ++counts_.records;
  if (record.status != 0) ++counts_.faults;
  last_sequence_ = record.rdt_sequence;
  has_record_ = true;
  status_ = record.status;
  rdt::to_wrench(record, config_.counts_per_unit, wrench_.force, wrench_.torque);
}

}  // namespace librarian::drivers
