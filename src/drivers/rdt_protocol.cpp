#include "librarian/drivers/rdt_protocol.h"

namespace librarian::drivers::rdt {
namespace {

void put_u16(std::uint8_t* out, std::uint16_t v) {
  out[0] = static_cast<std::uint8_t>(v >> 8);
  out[1] = static_cast<std::uint8_t>(v & 0xFF);
}

void put_u32(std::uint8_t* out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out[i] = static_cast<std::uint8_t>(v >> (24 - 8 * i));
}

std::uint32_t get_u32(const std::uint8_t* in) {
  return (std::uint32_t{in[0]} << 24) | (std::uint32_t{in[1]} << 16) | (std::uint32_t{in[2]} << 8) |
         std::uint32_t{in[3]};
}

}  // namespace

std::array<std::uint8_t, kRequestSize> encode_request(Command command, std::uint32_t sample_count) {
  std::array<std::uint8_t, kRequestSize> bytes{};
  put_u16(bytes.data(), kRequestHeader);
  put_u16(bytes.data() + 2, static_cast<std::uint16_t>(command));
  put_u32(bytes.data() + 4, sample_count);
  return bytes;
}

Decoded decode_record(std::span<const std::uint8_t> datagram) {
  if (datagram.size() != kRecordSize) return {std::nullopt, DecodeError::wrong_size};
  Record r;
  const std::uint8_t* p = datagram.data();
  r.rdt_sequence = get_u32(p);
  r.ft_sequence = get_u32(p + 4);
  r.status = get_u32(p + 8);
  // two's complement on the wire; the cast of the unsigned word keeps the bits
  for (std::size_t i = 0; i < r.counts.size(); ++i) r.counts[i] = static_cast<std::int32_t>(get_u32(p + 12 + 4 * i));
  return {r, std::nullopt};
}

std::array<std::uint8_t, kRecordSize> encode_record(const Record& record) {
  std::array<std::uint8_t, kRecordSize> bytes{};
  put_u32(bytes.data(), record.rdt_sequence);
  put_u32(bytes.data() + 4, record.ft_sequence);
  put_u32(bytes.data() + 8, record.status);
  for (std::size_t i = 0; i < record.counts.size(); ++i) {
    put_u32(bytes.data() + 12 + 4 * i, static_cast<std::uint32_t>(record.counts[i]));
  }
  return bytes;
}

bool is_newer(std::uint32_t sequence, std::uint32_t last) {
  const std::uint32_t ahead = sequence - last;
  return ahead != 0 && ahead < 0x80000000u;
}

void to_wrench(const Record& record, const CountsPerUnit& scale, Eigen::Vector3d& force, Eigen::Vector3d& torque) {
  for (int i = 0; i < 3; ++i) {
    force[i] = record.counts[static_cast<std::size_t>(i)] / scale.force;
    torque[i] = record.counts[static_cast<std::size_t>(i + 3)] / scale.torque;
  }
}

}  // namespace librarian::drivers::rdt
