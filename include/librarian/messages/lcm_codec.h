#pragma once
/// @file
/// Encoding and decoding of the LCM messages (librarian_msgs::*) that never trusts the bytes:
/// the code lcm-gen writes sizes a variable array from its length field before it checks
/// that the datagram holds it, and throws on some string lengths. decode() checks every
/// length field against the datagram first, catches what the generated code throws, and
/// takes a datagram only when it is exactly one message of the type, encoded as LCM encodes
/// it.

#include <algorithm>
#include <cstdint>
#include <exception>
#include <optional>
#include <span>
#include <vector>

#include "librarian_msgs/arm_command_t.hpp"
#include "librarian_msgs/arm_status_t.hpp"
#include "librarian_msgs/base_odometry_t.hpp"
#include "librarian_msgs/base_twist_t.hpp"
#include "librarian_msgs/camera_info_t.hpp"
#include "librarian_msgs/camera_trigger_t.hpp"
#include "librarian_msgs/emergency_stop_t.hpp"
#include "librarian_msgs/gripper_command_t.hpp"
#include "librarian_msgs/gripper_status_t.hpp"
#include "librarian_msgs/laser_scan_t.hpp"
#include "librarian_msgs/step_request_t.hpp"
#include "librarian_msgs/stereo_image_t.hpp"
#include "librarian_msgs/wrench_t.hpp"

namespace librarian::messages {

/// Why a datagram is not a message of the type asked. Error codes, not strings: a receiver
/// counts them.
enum class DecodeError {
  wrong_type,  ///< too short for the type's fingerprint, or another type's
  bad_length,  ///< an array's length field is negative or more than the datagram holds
  malformed,   ///< the fields do not decode, the datagram is longer, or not as LCM encodes the message
};

/// Where a message type's array length fields are (bytes from the datagram's start, after
/// the 8-byte fingerprint and the fixed fields before them) and how large an element is.
struct LengthField {
  int offset = 0;
  int element_size = 1;
};

template <typename Message>
struct LengthFields {
  static constexpr std::span<const LengthField> fields() { return {}; }
};
template <>
struct LengthFields<librarian_msgs::laser_scan_t> {
  // fingerprint 8, utime 8, sequence 8, four floats: num_ranges at 40
  static constexpr LengthField kFields[] = {{40, 4}};
  static constexpr std::span<const LengthField> fields() { return kFields; }
};
template <>
struct LengthFields<librarian_msgs::stereo_image_t> {
  // fingerprint 8, utime 8, sequence 8, width 4, height 4, readout 1: the sizes at 33 and 37
  static constexpr LengthField kFields[] = {{33, 1}, {37, 1}};
  static constexpr std::span<const LengthField> fields() { return kFields; }
};

/// The message's bytes, as LCM publishes them.
template <typename Message>
std::vector<std::uint8_t> encode(const Message& message) {
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(message.getEncodedSize()));
  message.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

/// Decodes `bytes` into `message` when they are exactly one `Message`; otherwise says why
/// (and `message` is unspecified). Never throws.
template <typename Message>
std::optional<DecodeError> decode(std::span<const std::uint8_t> bytes, Message& message) noexcept {
  const auto read_i32 = [&](int at) {
    const auto* p = bytes.data() + at;
    return static_cast<std::int32_t>((std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) |
                                     (std::uint32_t{p[2]} << 8) | std::uint32_t{p[3]});
  };
  if (bytes.size() < 8 || bytes.size() > 0x7FFFFFFF) return DecodeError::wrong_type;
  std::int64_t hash = 0;
  __int64_t_decode_array(bytes.data(), 0, 8, &hash, 1);
  if (hash != Message::getHash()) return DecodeError::wrong_type;
  const auto size = static_cast<std::int64_t>(bytes.size());
  for (const LengthField& f : LengthFields<Message>::fields()) {
    if (f.offset + 4 > size) return DecodeError::malformed;
    const std::int32_t n = read_i32(f.offset);
    if (n < 0 || static_cast<std::int64_t>(n) * f.element_size > size) return DecodeError::bad_length;
  }
  try {
    if (message.decode(bytes.data(), 0, static_cast<int>(size)) != size) return DecodeError::malformed;
    // only the message's own encoding: no string without its terminator, no boolean but 0 or 1
    const std::vector<std::uint8_t> again = encode(message);
    if (!std::equal(again.begin(), again.end(), bytes.begin(), bytes.end())) return DecodeError::malformed;
  } catch (const std::exception&) {
    return DecodeError::malformed;
  }
  return std::nullopt;
}

}  // namespace librarian::messages
