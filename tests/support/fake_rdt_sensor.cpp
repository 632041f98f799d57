#include "support/fake_rdt_sensor.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstring>
#include <stdexcept>

namespace librarian::testing {
namespace {

using drivers::rdt::Command;

std::uint16_t get_u16(const std::uint8_t* p) { return static_cast<std::uint16_t>((p[0] << 8) | p[1]); }

}  // namespace

FakeRdtSensor::FakeRdtSensor() {
  socket_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (socket_ < 0) throw std::runtime_error("fake RDT sensor: no socket");
  sockaddr_in here{};
  here.sin_family = AF_INET;
  here.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  here.sin_port = 0;
  socklen_t length = sizeof(here);
  if (::bind(socket_, reinterpret_cast<sockaddr*>(&here), sizeof(here)) != 0 ||
      ::getsockname(socket_, reinterpret_cast<sockaddr*>(&here), &length) != 0) {
    ::close(socket_);
    throw std::runtime_error("fake RDT sensor: cannot bind on loopback");
  }
  port_ = ntohs(here.sin_port);
  thread_ = std::jthread([this](const std::stop_token& stop) { serve(stop); });
}

FakeRdtSensor::~FakeRdtSensor() {
  thread_.request_stop();
  thread_.join();
  ::close(socket_);
}

void FakeRdtSensor::set_counts(const std::array<std::int32_t, 6>& counts) {
  const std::lock_guard lock(mutex_);
  record_.counts = counts;
}

void FakeRdtSensor::set_status(std::uint32_t status) {
  const std::lock_guard lock(mutex_);
  record_.status = status;
}

int FakeRdtSensor::requests(Command command) const {
  const std::lock_guard lock(mutex_);
  const auto it = requests_.find(static_cast<std::uint16_t>(command));
  return it == requests_.end() ? 0 : it->second;
}

void FakeRdtSensor::send_raw(std::span<const std::uint8_t> bytes) {
  sockaddr_in to{};
  {
    const std::lock_guard lock(mutex_);
    if (!has_client_) return;
    std::memcpy(&to, client_.data(), sizeof(to));
  }
  ::sendto(socket_, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof(to));
}

void FakeRdtSensor::handle_request(const std::uint8_t* bytes, long size) {
  if (size != static_cast<long>(drivers::rdt::kRequestSize) || get_u16(bytes) != drivers::rdt::kRequestHeader) return;
  const std::uint16_t command = get_u16(bytes + 2);
  const std::lock_guard lock(mutex_);
  ++requests_[command];
  if (command == static_cast<std::uint16_t>(Command::start_realtime)) streaming_ = true;
  if (command == static_cast<std::uint16_t>(Command::stop_streaming)) streaming_ = false;
}

void FakeRdtSensor::serve(const std::stop_token& stop) {
  std::array<std::uint8_t, 64> buffer{};
  while (!stop.stop_requested()) {
    pollfd waiting{socket_, POLLIN, 0};
    if (::poll(&waiting, 1, 1) > 0) {
      sockaddr_in from{};
      socklen_t length = sizeof(from);
      const long n =
          ::recvfrom(socket_, buffer.data(), buffer.size(), MSG_DONTWAIT, reinterpret_cast<sockaddr*>(&from), &length);
      if (n > 0) {
        {
          const std::lock_guard lock(mutex_);
          std::memcpy(client_.data(), &from, sizeof(from));
          has_client_ = true;
        }
        handle_request(buffer.data(), n);
      }
    }
    if (!streaming_ || silent_) continue;
    drivers::rdt::Record r;
    {
      const std::lock_guard lock(mutex_);
      r = record_;
    }
    r.rdt_sequence = sequence_++;
    r.ft_sequence = r.rdt_sequence * 4;
    send_raw(drivers::rdt::encode_record(r));
  }
}

}  // namespace librarian::testing
