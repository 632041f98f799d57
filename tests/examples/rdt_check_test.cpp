// examples/rdt_check, run as a deployment runs it, against the fake sensor on loopback
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "support/fake_rdt_sensor.h"
#include "support/run_command.h"

namespace librarian::testing {
namespace {

using ::testing::HasSubstr;

TEST(RdtCheckTest, ALinkThatHoldsIsReportedWithItsRateAndMeanWrench) {
  FakeRdtSensor fake;
  fake.set_counts({2'000'000, 0, -9'810'000, 0, 500'000, 0});
  const CommandResult r =
      run_program(RDT_CHECK_BINARY, "--address 127.0.0.1 --port " + std::to_string(fake.port()) + " --seconds 0.2");
  EXPECT_EQ(r.exit_code, 0) << r.stderr_text;
  EXPECT_THAT(r.stdout_text, HasSubstr("held for 0.20 s"));
  EXPECT_THAT(r.stdout_text, HasSubstr("0 malformed, 0 stale, 0 with a fault"));
  EXPECT_THAT(r.stdout_text, HasSubstr("mean force 2.0000 0.0000 -9.8100 N, torque 0.0000 0.5000 0.0000 N m"));
  // no bias unless asked: a check does not zero the sensor
  EXPECT_EQ(fake.requests(drivers::rdt::Command::set_software_bias), 0);
}

TEST(RdtCheckTest, ALinkThatFailsExitsOneAndSaysWhere) {
  FakeRdtSensor fake;
  fake.set_status(0x80000000u);
  const CommandResult faulty =
      run_program(RDT_CHECK_BINARY, "--address 127.0.0.1 --port " + std::to_string(fake.port()) + " --seconds 0.2");
  EXPECT_EQ(faulty.exit_code, 1);
  EXPECT_THAT(faulty.stderr_text, HasSubstr("the link to 127.0.0.1:" + std::to_string(fake.port()) + " failed"));
  EXPECT_THAT(faulty.stderr_text, HasSubstr("status 0x80000000"));
  // nothing at the port
  const int silent_port = fake.port() == 65535 ? 65534 : fake.port() + 1;
  const CommandResult none =
      run_program(RDT_CHECK_BINARY, "--address 127.0.0.1 --port " + std::to_string(silent_port) + " --seconds 0.1");
  EXPECT_EQ(none.exit_code, 1);
  EXPECT_THAT(none.stderr_text, HasSubstr("no record from the sensor at 127.0.0.1:" + std::to_string(silent_port)));
}

TEST(RdtCheckTest, BadArgumentsExitTwoAndNameTheField) {
  const CommandResult r = run_program(RDT_CHECK_BINARY, "--address 10.0.0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.stderr_text, HasSubstr("address"));
  EXPECT_NE(run_program(RDT_CHECK_BINARY, "").exit_code, 0);  // --address is required
}

}  // namespace
}  // namespace librarian::testing
