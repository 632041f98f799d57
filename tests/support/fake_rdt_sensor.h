#pragma once
// A network force/torque sensor on loopback, for tests of the RDT driver (libfranka's mock
// server): it answers RDT requests on 127.0.0.1 and streams records at about 1 kHz while
// asked to, from a thread of its own. Tests inject what a real link does: silence,
// reordered, repeated and malformed datagrams, device faults.

#include <array>
#include <atomic>
#include <cstdint>
#include <map>
#include <mutex>
#include <span>
#include <thread>

#include "librarian/drivers/rdt_protocol.h"

namespace librarian::testing {

class FakeRdtSensor {
 public:
  /// Binds an ephemeral UDP port on 127.0.0.1 and starts serving.
  FakeRdtSensor();
  ~FakeRdtSensor();
  FakeRdtSensor(const FakeRdtSensor&) = delete;
  FakeRdtSensor& operator=(const FakeRdtSensor&) = delete;

  std::uint16_t port() const { return port_; }

  /// The readings (counts) and status word of the records streamed from now on.
  void set_counts(const std::array<std::int32_t, 6>& counts);
  void set_status(std::uint32_t status);
  /// While silent, no record is streamed even when asked to (a lost link).
  void set_silent(bool silent) { silent_ = silent; }

  /// Sends `bytes` to the client now, as one datagram (none before a client asked).
  void send_raw(std::span<const std::uint8_t> bytes);
  /// The next record's rdt sequence number.
  std::uint32_t next_sequence() const { return sequence_; }
  /// Requests received with this command word (and a correct header).
  int requests(drivers::rdt::Command command) const;
  bool streaming() const { return streaming_; }

 private:
  void serve(const std::stop_token& stop);
  void handle_request(const std::uint8_t* bytes, long size);

  int socket_ = -1;
  std::uint16_t port_ = 0;
  mutable std::mutex mutex_;
  drivers::rdt::Record record_;
  std::map<std::uint16_t, int> requests_;
  bool has_client_ = false;
  std::array<std::uint8_t, 16> client_{};  // the sockaddr_in the last request came from
  std::atomic<bool> silent_{false};
  std::atomic<bool> streaming_{false};
  std::atomic<std::uint32_t> sequence_{1};
  std::jthread thread_;
};

}  // namespace librarian::testing
