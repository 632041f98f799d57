#include "librarian/drivers/rdt_protocol.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace librarian::drivers::rdt {
namespace {

TEST(RdtProtocolTest, RequestsAreTheHeaderTheCommandAndTheCountBigEndian) {
  EXPECT_EQ(encode_request(Command::start_realtime),
            (std::array<std::uint8_t, 8>{0x12, 0x34, 0x00, 0x02, 0x00, 0x00, 0x00, 0x00}));
  EXPECT_EQ(encode_request(Command::set_software_bias),
            (std::array<std::uint8_t, 8>{0x12, 0x34, 0x00, 0x42, 0x00, 0x00, 0x00, 0x00}));
  EXPECT_EQ(encode_request(Command::start_buffered, 0x01020304u),
            (std::array<std::uint8_t, 8>{0x12, 0x34, 0x00, 0x03, 0x01, 0x02, 0x03, 0x04}));
  EXPECT_EQ(encode_request(Command::stop_streaming)[3], 0x00);
}

TEST(RdtProtocolTest, ARecordIsDecodedFieldByFieldWithSignedCounts) {
  // rdt sequence 258, ft sequence 0x01000000, status 0, Fx = -1, Fy = 2, Fz = 1000000,
  // Tx = -2147483648, Ty = 2147483647, Tz = 0
  const std::vector<std::uint8_t> bytes = {0x00, 0x00, 0x01, 0x02, 0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
                                           0xFF, 0xFF, 0xFF, 0xFF, 0x00, 0x00, 0x00, 0x02, 0x00, 0x0F, 0x42, 0x40,
                                           0x80, 0x00, 0x00, 0x00, 0x7F, 0xFF, 0xFF, 0xFF, 0x00, 0x00, 0x00, 0x00};
  const Decoded d = decode_record(bytes);
  ASSERT_TRUE(d.record);
  EXPECT_FALSE(d.error);
  EXPECT_EQ(d.record->rdt_sequence, 258u);
  EXPECT_EQ(d.record->ft_sequence, 0x01000000u);
  EXPECT_EQ(d.record->status, 0u);
  EXPECT_EQ(d.record->counts, (std::array<std::int32_t, 6>{-1, 2, 1000000, INT32_MIN, INT32_MAX, 0}));
  // and back
  const auto again = encode_record(*d.record);
  EXPECT_TRUE(std::equal(again.begin(), again.end(), bytes.begin()));
}

TEST(RdtProtocolTest, ADatagramOfAnyOtherSizeIsNoRecord) {
  for (const std::size_t size : {0, 1, 8, 35, 37, 72, 1500}) {
    const std::vector<std::uint8_t> bytes(size, 0xAB);
    const Decoded d = decode_record(bytes);
    EXPECT_FALSE(d.record) << size;
    ASSERT_TRUE(d.error) << size;
    EXPECT_EQ(*d.error, DecodeError::wrong_size);
  }
}

TEST(RdtProtocolTest, CountsAreScaledByTheCalibration) {
  Record r;
  r.counts = {1000000, -2500000, 0, 500, -1000, 250};
  Eigen::Vector3d force, torque;
  to_wrench(r, {1'000'000.0, 1000.0}, force, torque);
  EXPECT_DOUBLE_EQ(force.x(), 1.0);
  EXPECT_DOUBLE_EQ(force.y(), -2.5);
  EXPECT_DOUBLE_EQ(force.z(), 0.0);
  EXPECT_DOUBLE_EQ(torque.x(), 0.5);
  EXPECT_DOUBLE_EQ(torque.y(), -1.0);
  EXPECT_DOUBLE_EQ(torque.z(), 0.25);
}

TEST(RdtProtocolTest, SequencesCompareAcrossTheCountersWrap) {
  EXPECT_TRUE(is_newer(2, 1));
  EXPECT_FALSE(is_newer(1, 1));
  EXPECT_FALSE(is_newer(1, 2));
  EXPECT_TRUE(is_newer(0, 0xFFFFFFFFu));
  EXPECT_TRUE(is_newer(5, 0xFFFFFFF0u));
  EXPECT_FALSE(is_newer(0xFFFFFFF0u, 5));
}

TEST(RdtProtocolTest, RandomAndMutatedDatagramsNeverDecodeWrongly) {
  // 100,000 datagrams: random bytes of random sizes, and good records with bytes flipped,
  // cut or extended. Only 36 bytes decode, and a decoded record re-encodes to its bytes
  std::mt19937 random(7);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<int> size(0, 80);
  int decoded = 0;
  for (int i = 0; i < 100'000; ++i) {
    std::vector<std::uint8_t> bytes;
    if (i % 2 == 0) {
      bytes.resize(static_cast<std::size_t>(size(random)));
      for (auto& b : bytes) b = static_cast<std::uint8_t>(byte(random));
    } else {
      Record r;
      r.rdt_sequence = static_cast<std::uint32_t>(i);
      const auto good = encode_record(r);
      bytes.assign(good.begin(), good.end());
      bytes[static_cast<std::size_t>(byte(random)) % bytes.size()] ^= static_cast<std::uint8_t>(1 + byte(random) % 255);
      if (i % 6 == 1) bytes.resize(static_cast<std::size_t>(size(random)));
    }
    const Decoded d = decode_record(bytes);
    ASSERT_EQ(d.record.has_value(), bytes.size() == kRecordSize);
    ASSERT_NE(d.record.has_value(), d.error.has_value());
    if (d.record) {
      ++decoded;
      const auto again = encode_record(*d.record);
      ASSERT_TRUE(std::equal(again.begin(), again.end(), bytes.begin()));
    }
  }
  EXPECT_GT(decoded, 30'000);
}

}  // namespace
}  // namespace librarian::drivers::rdt
