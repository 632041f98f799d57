#include "librarian/drivers/rdt_force_torque_sensor.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <random>
#include <thread>
#include <vector>

#include "librarian/common/error.h"
#include "support/fake_rdt_sensor.h"

namespace librarian::drivers {
namespace {

using ::testing::HasSubstr;
using Clock = std::chrono::steady_clock;

// the sensor's config toward the fake: 1e6 counts per N, 1e3 per N m
RdtSensorConfig config_for(const testing::FakeRdtSensor& fake) {
  RdtSensorConfig c;
  c.address = "127.0.0.1";
  c.port = fake.port();
  c.counts_per_unit = {1'000'000.0, 1000.0};
  c.link_timeout = 0.05;
  return c;
}

class RdtSensorTest : public ::testing::Test {
 protected:
  hal::Time now() const { return std::chrono::duration<double>(Clock::now() - start_); }
  // reads for `seconds` of wall time, every millisecond; the last status
  hal::ReturnStatus read_for(RdtForceTorqueSensor& sensor, double seconds) {
    hal::ReturnStatus status = hal::ReturnStatus::error;
    for (const auto until = Clock::now() + std::chrono::duration<double>(seconds); Clock::now() < until;) {
      status = sensor.read(now(), hal::Duration(0.001));
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return status;
  }

  testing::FakeRdtSensor fake_;
  Clock::time_point start_ = Clock::now();
};

TEST_F(RdtSensorTest, ActivationBiasesAndStartsTheStreamAndReadsTheWrench) {
  fake_.set_counts({1'500'000, -250'000, 9'810'000, 100, -50, 0});
  RdtForceTorqueSensor sensor("wrist", config_for(fake_));
  sensor.configure();
  sensor.activate();
  EXPECT_EQ(fake_.requests(rdt::Command::set_software_bias), 1);
  EXPECT_EQ(fake_.requests(rdt::Command::start_realtime), 1);
  EXPECT_EQ(read_for(sensor, 0.02), hal::ReturnStatus::ok);
  EXPECT_TRUE(sensor.wrench().force.isApprox(Eigen::Vector3d(1.5, -0.25, 9.81)));
  EXPECT_TRUE(sensor.wrench().torque.isApprox(Eigen::Vector3d(0.1, -0.05, 0.0)));
  EXPECT_GT(sensor.counts().records, 0u);
  EXPECT_EQ(sensor.counts().malformed, 0u);
  sensor.deactivate();
  // the stop request reaches the fake from its own thread
  for (int i = 0; i < 200 && fake_.streaming(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_EQ(fake_.requests(rdt::Command::stop_streaming), 1);
  EXPECT_FALSE(fake_.streaming());
}

TEST_F(RdtSensorTest, ASilentLinkIsAnErrorWithinItsTimeoutAndRecovers) {
  RdtForceTorqueSensor sensor("wrist", config_for(fake_));
  sensor.configure();
  sensor.activate();
  ASSERT_EQ(read_for(sensor, 0.02), hal::ReturnStatus::ok);
  fake_.set_silent(true);
  const auto silent_from = Clock::now();
  hal::ReturnStatus status = hal::ReturnStatus::ok;
  while (status == hal::ReturnStatus::ok && Clock::now() - silent_from < std::chrono::seconds(1)) {
    status = sensor.read(now(), hal::Duration(0.001));
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_EQ(status, hal::ReturnStatus::error);
  // within the 50 ms timeout (and the scheduling of a loaded machine), well within a second
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - silent_from).count(), 0.5);
  fake_.set_silent(false);
  EXPECT_EQ(read_for(sensor, 0.02), hal::ReturnStatus::ok);
}

TEST_F(RdtSensorTest, StaleAndMalformedDatagramsAreCountedAndNeverUsed) {
  fake_.set_counts({1'000'000, 0, 0, 0, 0, 0});
  RdtSensorConfig c = config_for(fake_);
  c.link_timeout = 10.0;  // the silence below is not what is tested
  RdtForceTorqueSensor sensor("wrist", c);
  sensor.configure();
  sensor.activate();
  fake_.set_silent(true);
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_EQ(sensor.read(now(), hal::Duration(0.001)), hal::ReturnStatus::ok);
  const RdtLinkCounts before = sensor.counts();
  // an old record with another reading, a repeated one, and datagrams that are not records
  rdt::Record old;
  old.rdt_sequence = fake_.next_sequence() - 5;
  old.counts = {-7'000'000, 0, 0, 0, 0, 0};
  fake_.send_raw(rdt::encode_record(old));
  fake_.send_raw(rdt::encode_record(old));
  const std::vector<std::uint8_t> short_one(20, 0x11), long_one(3000, 0x22), empty;
  fake_.send_raw(short_one);
  fake_.send_raw(long_one);
  fake_.send_raw(empty);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(sensor.read(now(), hal::Duration(0.001)), hal::ReturnStatus::ok);
  EXPECT_EQ(sensor.counts().stale - before.stale, 2u);
  EXPECT_EQ(sensor.counts().malformed - before.malformed, 3u);
  EXPECT_EQ(sensor.counts().records, before.records);
  EXPECT_DOUBLE_EQ(sensor.wrench().force.x(), 1.0);
  // a newer record, out of order with the ones the fake will send, is taken
  rdt::Record ahead;
  ahead.rdt_sequence = fake_.next_sequence() + 100;
  ahead.counts = {2'000'000, 0, 0, 0, 0, 0};
  fake_.send_raw(rdt::encode_record(ahead));
  fake_.set_silent(false);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(sensor.read(now(), hal::Duration(0.001)), hal::ReturnStatus::ok);
  EXPECT_DOUBLE_EQ(sensor.wrench().force.x(), 2.0);
  // the fake's own, older sequence numbers are now stale
  EXPECT_GT(sensor.counts().stale - before.stale, 2u);
}

TEST_F(RdtSensorTest, ADeviceFaultInTheStatusWordIsAnError) {
  RdtForceTorqueSensor sensor("wrist", config_for(fake_));
  sensor.configure();
  sensor.activate();
  ASSERT_EQ(read_for(sensor, 0.01), hal::ReturnStatus::ok);
  fake_.set_status(0x80010000u);
  EXPECT_EQ(read_for(sensor, 0.02), hal::ReturnStatus::error);
  EXPECT_EQ(sensor.status(), 0x80010000u);
  EXPECT_GT(sensor.counts().faults, 0u);
  fake_.set_status(0);
  EXPECT_EQ(read_for(sensor, 0.02), hal::ReturnStatus::ok);
}

TEST_F(RdtSensorTest, NoSensorAnsweringFailsTheActivationAndNamesWhere) {
  RdtSensorConfig c = config_for(fake_);
  c.port = static_cast<std::uint16_t>(fake_.port() == 65535 ? 65534 : fake_.port() + 1);
  c.first_record_timeout = 0.2;
  RdtForceTorqueSensor sensor("wrist", c);
  sensor.configure();
  EXPECT_THAT([&] { sensor.activate(); },
              ::testing::ThrowsMessage<hal::SetupError>(HasSubstr("no record from the sensor at 127.0.0.1:")));
  EXPECT_EQ(sensor.state(), hal::LifecycleState::inactive);
}

TEST_F(RdtSensorTest, AConfigOutOfRangeIsNamed) {
  RdtSensorConfig c = config_for(fake_);
  c.address = "192.168.1";
  EXPECT_THAT([&] { RdtForceTorqueSensor("wrist", c); }, ::testing::ThrowsMessage<InputError>(HasSubstr("address")));
  c = config_for(fake_);
  c.counts_per_unit.torque = 0.0;
  EXPECT_THAT([&] { RdtForceTorqueSensor("wrist", c); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("counts_per_unit.torque")));
  c = config_for(fake_);
  c.link_timeout = -1.0;
  EXPECT_THAT([&] { RdtForceTorqueSensor("wrist", c); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("link_timeout")));
}

TEST_F(RdtSensorTest, AHundredThousandRandomDatagramsCrashNothingAndAreAllAccountedFor) {
  RdtSensorConfig c = config_for(fake_);
  c.link_timeout = 100.0;
  RdtForceTorqueSensor sensor("wrist", c);
  sensor.configure();
  sensor.activate();
  fake_.set_silent(true);
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  sensor.read(now(), hal::Duration(0.001));
  const RdtLinkCounts before = sensor.counts();
  std::mt19937 random(11);
  std::uniform_int_distribution<int> byte(0, 255), size(0, 72);
  // in batches the socket's buffer holds, each read before the next
  for (int batch = 0; batch < 1000; ++batch) {
    for (int i = 0; i < 100; ++i) {
      std::vector<std::uint8_t> bytes(static_cast<std::size_t>(i % 3 == 0 ? 36 : size(random)));
      for (auto& b : bytes) b = static_cast<std::uint8_t>(byte(random));
      fake_.send_raw(bytes);
    }
    sensor.read(now(), hal::Duration(0.001));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(10));
  sensor.read(now(), hal::Duration(0.001));
  const RdtLinkCounts& after = sensor.counts();
  const std::uint64_t got = after.datagrams - before.datagrams;
  // loopback drops none while the buffer holds them; every one received is accounted for
  EXPECT_GE(got, 99'000u);
  EXPECT_EQ(got,
            (after.records - before.records) + (after.malformed - before.malformed) + (after.stale - before.stale));
  EXPECT_TRUE(sensor.wrench().force.allFinite());
  EXPECT_TRUE(sensor.wrench().torque.allFinite());
}

}  // namespace
}  // namespace librarian::drivers
