#pragma once
/// @file
/// ATI's Raw Data Transfer (RDT) protocol of a network force/torque sensor (Net F/T and its
/// kin): UDP on port 49152, big-endian. The client sends 8-byte requests; the sensor answers
/// with 36-byte records, one a sample while it streams. Encoding and decoding only: no
/// sockets here, so every byte sequence can be checked (tests/drivers/rdt_protocol_test.cpp).

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include <Eigen/Core>

namespace librarian::drivers::rdt {

inline constexpr std::uint16_t kDefaultPort = 49152;
/// The first two bytes of every request.
inline constexpr std::uint16_t kRequestHeader = 0x1234;
inline constexpr std::size_t kRequestSize = 8;
inline constexpr std::size_t kRecordSize = 36;

/// The request's command word.
enum class Command : std::uint16_t {
  stop_streaming = 0x0000,
  start_realtime = 0x0002,  ///< one record a sample, as fast as the sensor samples
  start_buffered = 0x0003,  ///< records sent in bursts
  set_software_bias = 0x0042,
};

/// A request: `sample_count` records to stream (0: until told to stop).
std::array<std::uint8_t, kRequestSize> encode_request(Command command, std::uint32_t sample_count = 0);

/// One record as the sensor sends it: sequence numbers, status word and the six readings in
/// counts (Fx, Fy, Fz, Tx, Ty, Tz).
struct Record {
  std::uint32_t rdt_sequence = 0;  ///< the record's own number, one more per record sent
  std::uint32_t ft_sequence = 0;   ///< the sample's number inside the sensor
  std::uint32_t status = 0;        ///< 0 when healthy; any bit set is a device fault
  std::array<std::int32_t, 6> counts{};
};

/// Why a datagram is not a record. Error codes, not strings: the driver counts them.
enum class DecodeError { wrong_size };

/// A decoded datagram: the record, or why it is not one.
struct Decoded {
  std::optional<Record> record;
  std::optional<DecodeError> error;
};

/// The record in `datagram`, which must be exactly kRecordSize bytes. Never throws.
Decoded decode_record(std::span<const std::uint8_t> datagram);

/// The record's bytes, as the sensor sends them (for fake sensors and tests).
std::array<std::uint8_t, kRecordSize> encode_record(const Record& record);

/// Whether `sequence` comes after `last` (serial-number arithmetic, so the 32-bit counter may
/// wrap): a record not newer than the last one taken is stale or reordered.
bool is_newer(std::uint32_t sequence, std::uint32_t last);

/// The sensor's resolution, from its configuration (the calibration's counts per unit,
/// as its web page or `netftapi2.xml` gives them).
struct CountsPerUnit {
  double force = 1'000'000.0;   ///< counts per N. Range: > 0.
  double torque = 1'000'000.0;  ///< counts per N m. Range: > 0.
};

/// The record's force (N) and torque (N m): counts over counts per unit.
void to_wrench(const Record& record, const CountsPerUnit& scale, Eigen::Vector3d& force, Eigen::Vector3d& torque);

}  // namespace librarian::drivers::rdt
