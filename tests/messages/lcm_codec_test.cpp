#include "librarian/messages/lcm_codec.h"

#include <gtest/gtest.h>

#include <unistd.h>
#include <chrono>
#include <lcm/lcm-cpp.hpp>
#include <random>
#include <string>

#include "librarian/messages/channels.h"

namespace librarian::messages {
namespace {

librarian_msgs::laser_scan_t a_scan() {
  librarian_msgs::laser_scan_t m;
  m.utime = 1'000'000;
  m.sequence = 7;
  m.angle_min = -1.5f;
  m.angle_increment = 0.01f;
  m.range_min = 0.05f;
  m.range_max = 8.0f;
  m.num_ranges = 5;
  m.ranges = {1.0f, 1.5f, 2.0f, 2.5f, 3.0f};
  return m;
}

librarian_msgs::stereo_image_t a_pair() {
  librarian_msgs::stereo_image_t m;
  m.utime = 42;
  m.sequence = 3;
  m.width = 4;
  m.height = 2;
  m.readout = librarian_msgs::stereo_image_t::READOUT_DECIMATED;
  m.left_size = m.right_size = 4 * 2 * 3;
  m.left.assign(24, 10);
  m.right.assign(24, 200);
  return m;
}

librarian_msgs::emergency_stop_t a_stop() {
  librarian_msgs::emergency_stop_t m;
  m.utime = 5;
  m.sequence = 1;
  m.stop = true;
  m.source = "operator";
  return m;
}

librarian_msgs::camera_info_t an_info() {
  librarian_msgs::camera_info_t m;
  m.utime = 9;
  m.sequence = 4;
  m.width = 640;
  m.height = 240;
  m.left_k[0] = m.right_k[0] = 500.0;
  m.ee_t_left[3] = -0.045;
  m.full_readout_factor = 2;
  m.end_effector_frame = "tcp";
  return m;
}

template <typename Message>
Message round_trip(const Message& m) {
  Message back;
  const std::vector<std::uint8_t> bytes = encode(m);
  EXPECT_FALSE(decode<Message>(bytes, back));
  EXPECT_EQ(encode(back), bytes);
  return back;
}

TEST(LcmCodecTest, EveryMessageComesBackAsItWasSent) {
  librarian_msgs::arm_status_t arm;
  arm.utime = 1;
  arm.sequence = 2;
  for (int j = 0; j < 7; ++j) arm.position[j] = 0.1 * j;
  arm.fault = librarian_msgs::arm_status_t::FAULT_JOINT_LIMIT;
  EXPECT_EQ(round_trip(arm).position[6], arm.position[6]);
  EXPECT_EQ(round_trip(arm).fault, 1);
  librarian_msgs::arm_command_t command;
  command.velocity[3] = -0.5;
  EXPECT_EQ(round_trip(command).velocity[3], -0.5);
  librarian_msgs::base_odometry_t odometry;
  odometry.yaw = 0.25;
  EXPECT_EQ(round_trip(odometry).yaw, 0.25);
  librarian_msgs::base_twist_t twist;
  twist.vy = 0.1;
  EXPECT_EQ(round_trip(twist).vy, 0.1);
  EXPECT_EQ(round_trip(a_scan()).ranges, a_scan().ranges);
  EXPECT_EQ(round_trip(an_info()).end_effector_frame, "tcp");
  EXPECT_EQ(round_trip(an_info()).ee_t_left[3], -0.045);
  librarian_msgs::step_request_t step;
  step.target_utime = 2000;
  EXPECT_EQ(round_trip(step).target_utime, 2000);
  librarian_msgs::camera_trigger_t trigger;
  trigger.readout = librarian_msgs::stereo_image_t::READOUT_FULL;
  EXPECT_EQ(round_trip(trigger).readout, 1);
  librarian_msgs::gripper_status_t gripper;
  gripper.width = 0.034;
  EXPECT_EQ(round_trip(gripper).width, 0.034);
  librarian_msgs::gripper_command_t grip;
  grip.max_force = 35.0;
  EXPECT_EQ(round_trip(grip).max_force, 35.0);
  librarian_msgs::wrench_t wrench;
  wrench.force[2] = -9.81;
  EXPECT_EQ(round_trip(wrench).force[2], -9.81);
  EXPECT_EQ(round_trip(a_pair()).right, a_pair().right);
  EXPECT_EQ(round_trip(a_stop()).source, "operator");
}

TEST(LcmCodecTest, AnotherTypeOrTooFewBytesIsTheWrongType) {
  librarian_msgs::wrench_t wrench;
  EXPECT_EQ(decode<librarian_msgs::wrench_t>(encode(librarian_msgs::base_twist_t{}), wrench), DecodeError::wrong_type);
  const std::vector<std::uint8_t> few = {1, 2, 3};
  EXPECT_EQ(decode<librarian_msgs::wrench_t>(few, wrench), DecodeError::wrong_type);
}

TEST(LcmCodecTest, ALengthFieldTheDatagramCannotHoldIsRefusedBeforeAnythingIsAllocated) {
  librarian_msgs::laser_scan_t scan;
  for (const std::uint32_t length : {0x7FFFFFFFu, 0x80000000u, 0xFFFFFFFFu, 1000u}) {
    std::vector<std::uint8_t> bytes = encode(a_scan());
    for (int i = 0; i < 4; ++i)
      bytes[40 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(length >> (24 - 8 * i));
    EXPECT_EQ(decode<librarian_msgs::laser_scan_t>(bytes, scan), DecodeError::bad_length) << length;
  }
  librarian_msgs::stereo_image_t pair;
  std::vector<std::uint8_t> bytes = encode(a_pair());
  bytes[37] = 0x7F;  // right_size near 2^31
  EXPECT_EQ(decode<librarian_msgs::stereo_image_t>(bytes, pair), DecodeError::bad_length);
}

TEST(LcmCodecTest, TruncatedExtendedOrBadStringsAreMalformedAndNeverThrow) {
  librarian_msgs::laser_scan_t scan;
  std::vector<std::uint8_t> bytes = encode(a_scan());
  bytes.push_back(0);
  EXPECT_EQ(decode<librarian_msgs::laser_scan_t>(bytes, scan), DecodeError::malformed);
  bytes.resize(bytes.size() - 6);
  EXPECT_EQ(decode<librarian_msgs::laser_scan_t>(bytes, scan), DecodeError::malformed);
  // the string's length field (after fingerprint, utime, sequence and the boolean) set to 0
  // and to -5, which the generated code would take for a huge string
  librarian_msgs::emergency_stop_t stop;
  for (const std::uint8_t first : {0x00, 0xFF}) {
    std::vector<std::uint8_t> b = encode(a_stop());
    b[25] = first;
    b[26] = first;
    b[27] = first;
    b[28] = first == 0 ? 0x00 : 0xFB;
    EXPECT_EQ(decode<librarian_msgs::emergency_stop_t>(b, stop), DecodeError::malformed);
  }
}

template <typename Message>
int fuzz(const Message& sample, std::mt19937& random, int count) {
  std::uniform_int_distribution<int> byte(0, 255);
  const std::vector<std::uint8_t> good = encode(sample);
  int decoded = 0;
  for (int i = 0; i < count; ++i) {
    std::vector<std::uint8_t> bytes = good;
    const int flips = 1 + i % 4;
    for (int k = 0; k < flips; ++k)
      bytes[static_cast<std::size_t>(byte(random)) % bytes.size()] ^= static_cast<std::uint8_t>(1 + byte(random) % 255);
    if (i % 5 == 0) bytes.resize(static_cast<std::size_t>(byte(random)) % (bytes.size() + 8));
    if (i % 7 == 0)
      for (auto& b : bytes) b = static_cast<std::uint8_t>(byte(random));
    Message m;
    if (!decode<Message>(bytes, m)) {
      ++decoded;
      EXPECT_EQ(encode(m), bytes);
    }
  }
  return decoded;
}

TEST(LcmCodecTest, AHundredThousandMutatedDatagramsCrashNothing) {
  std::mt19937 random(3);
  int decoded = 0;
  decoded += fuzz(librarian_msgs::arm_status_t{}, random, 10'000);
  decoded += fuzz(librarian_msgs::arm_command_t{}, random, 10'000);
  decoded += fuzz(librarian_msgs::base_odometry_t{}, random, 10'000);
  decoded += fuzz(librarian_msgs::base_twist_t{}, random, 10'000);
  decoded += fuzz(a_scan(), random, 10'000);
  decoded += fuzz(librarian_msgs::gripper_status_t{}, random, 10'000);
  decoded += fuzz(librarian_msgs::gripper_command_t{}, random, 10'000);
  decoded += fuzz(librarian_msgs::wrench_t{}, random, 10'000);
  decoded += fuzz(a_pair(), random, 10'000);
  decoded += fuzz(a_stop(), random, 10'000);
  decoded += fuzz(librarian_msgs::step_request_t{}, random, 10'000);
  decoded += fuzz(librarian_msgs::camera_trigger_t{}, random, 10'000);
  decoded += fuzz(an_info(), random, 10'000);
  // a flip in the fields keeps a message; one in the fingerprint or a length does not
  EXPECT_GT(decoded, 13'000);
  EXPECT_LT(decoded, 117'000);
}

// receives one channel's raw datagrams
struct Inbox {
  std::vector<std::vector<std::uint8_t>> datagrams;
  void on(const lcm::ReceiveBuffer* buffer, const std::string&) {
    const auto* p = static_cast<const std::uint8_t*>(buffer->data);
    datagrams.emplace_back(p, p + buffer->data_size);
  }
};

TEST(LcmCodecTest, AWrenchGoesOverLoopbackMulticastAndComesBackDecoded) {
  lcm::LCM lcm{std::string(kLoopbackProvider)};
  ASSERT_TRUE(lcm.good()) << "LCM cannot open " << kLoopbackProvider;
  // a channel of this process alone: tests running side by side share the multicast group
  const std::string channel = std::string(kWrench.name) + "_TEST_" + std::to_string(::getpid());
  Inbox inbox;
  lcm.subscribe(channel, &Inbox::on, &inbox);
  librarian_msgs::wrench_t sent;
  sent.utime = 123456;
  sent.sequence = 9;
  sent.force[0] = 1.25;
  sent.torque[2] = -0.5;
  const std::vector<std::uint8_t> bytes = encode(sent);
  ASSERT_EQ(lcm.publish(channel, bytes.data(), static_cast<unsigned>(bytes.size())), 0);
  for (int i = 0; i < 20 && inbox.datagrams.empty(); ++i) lcm.handleTimeout(50);
  ASSERT_EQ(inbox.datagrams.size(), 1u);
  librarian_msgs::wrench_t got;
  ASSERT_FALSE(decode<librarian_msgs::wrench_t>(inbox.datagrams[0], got));
  EXPECT_EQ(got.sequence, 9);
  EXPECT_EQ(got.force[0], 1.25);
  EXPECT_EQ(got.torque[2], -0.5);
}

}  // namespace
}  // namespace librarian::messages
