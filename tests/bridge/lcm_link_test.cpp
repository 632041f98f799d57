#include "librarian/bridge/lcm_link.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "librarian_msgs/emergency_stop_t.hpp"
#include "librarian_msgs/wrench_t.hpp"
#include "support/input_error.h"
#include "support/served_robot.h"

namespace librarian::bridge {
namespace {

// two ends of one test's channels
struct Ends {
  std::string prefix = testing::unique_channel_prefix();
  LcmLink sender{testing::test_provider(), prefix};
  LcmLink receiver{testing::test_provider(), prefix};
};

// handles on `link` until `n` messages came or half a second passed
void handle_until(LcmLink& link, const std::vector<std::int64_t>& got, std::size_t n) {
  for (int i = 0; i < 50 && got.size() < n; ++i) link.handle(std::chrono::milliseconds(10));
}

TEST(LcmLinkTest, MessagesArriveWithTheirSequenceNumbers) {
  Ends e;
  std::vector<std::int64_t> got;
  e.receiver.subscribe<librarian_msgs::wrench_t>(messages::kWrench,
                                                 [&](const librarian_msgs::wrench_t& m) { got.push_back(m.sequence); });
  librarian_msgs::wrench_t w{};
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(e.sender.publish(messages::kWrench, w));
  handle_until(e.receiver, got, 3);
  EXPECT_EQ(got, (std::vector<std::int64_t>{1, 2, 3}));
  EXPECT_EQ(e.receiver.counts(messages::kWrench).accepted, 3);
  EXPECT_EQ(e.receiver.channel_name(messages::kWrench), e.prefix + "LIBRARIAN_WRENCH");
}

TEST(LcmLinkTest, MalformedStaleAndRepeatedDatagramsAreCountedAndDropped) {
  Ends e;
  std::vector<std::int64_t> got;
  e.receiver.subscribe<librarian_msgs::wrench_t>(messages::kWrench,
                                                 [&](const librarian_msgs::wrench_t& m) { got.push_back(m.sequence); });
  librarian_msgs::wrench_t w{};
  const auto send = [&](std::int64_t sequence) {
    w.sequence = sequence;
    e.sender.publish_bytes(messages::kWrench, messages::encode(w));
  };
  send(10);
  send(10);  // repeated
  send(7);   // out of order
  send(11);
  send(5);  // behind, within the restart gap: stale
  std::vector<std::uint8_t> bytes = messages::encode(w);
  bytes.resize(bytes.size() - 3);
  e.sender.publish_bytes(messages::kWrench, bytes);  // truncated
  // until all six are in, taken or dropped (a loaded machine delivers late)
  const auto in = [&] {
    const ChannelCounts c = e.receiver.counts(messages::kWrench);
    return c.accepted + c.out_of_order + c.malformed;
  };
  for (int i = 0; i < 200 && in() < 6; ++i) e.receiver.handle(std::chrono::milliseconds(10));
  EXPECT_EQ(got, (std::vector<std::int64_t>{10, 11}));
  const ChannelCounts c = e.receiver.counts(messages::kWrench);
  EXPECT_EQ(c.accepted, 2);
  EXPECT_EQ(c.out_of_order, 3);
  EXPECT_EQ(c.malformed, 1);
  EXPECT_EQ(c.restarts, 0);
}

TEST(LcmLinkTest, APublisherFarBehindHasRestartedAndIsTakenAgain) {
  Ends e;
  std::vector<std::int64_t> got;
  e.receiver.subscribe<librarian_msgs::wrench_t>(messages::kWrench,
                                                 [&](const librarian_msgs::wrench_t& m) { got.push_back(m.sequence); });
  librarian_msgs::wrench_t w{};
  w.sequence = 5000;
  e.sender.publish_bytes(messages::kWrench, messages::encode(w));
  w.sequence = 1;
  e.sender.publish_bytes(messages::kWrench, messages::encode(w));
  handle_until(e.receiver, got, 2);
  EXPECT_EQ(got, (std::vector<std::int64_t>{5000, 1}));
  EXPECT_EQ(e.receiver.counts(messages::kWrench).restarts, 1);
}

TEST(LcmLinkTest, AnUnorderedChannelTakesEveryWellFormedMessage) {
  Ends e;
  std::vector<std::int64_t> got;
  e.receiver.subscribe<librarian_msgs::emergency_stop_t>(
      messages::kEmergencyStop, [&](const librarian_msgs::emergency_stop_t& m) { got.push_back(m.sequence); }, false);
  librarian_msgs::emergency_stop_t stop{};
  stop.source = "operator";
  for (const std::int64_t s : {3, 3, 1}) {
    stop.sequence = s;
    e.sender.publish_bytes(messages::kEmergencyStop, messages::encode(stop));
  }
  handle_until(e.receiver, got, 3);
  EXPECT_EQ(got, (std::vector<std::int64_t>{3, 3, 1}));
}

TEST(LcmLinkTest, APrefixOtherThanLettersDigitsAndUnderscoresIsAnInputError) {
  EXPECT_THAT(testing::input_error_of([] { LcmLink link(std::string(messages::kLoopbackProvider), "A.B"); }),
              ::testing::HasSubstr("letters, digits and '_'"));
}

}  // namespace
}  // namespace librarian::bridge
