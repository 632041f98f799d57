#include "librarian/hal/hardware_component.h"

#include <gtest/gtest.h>

namespace librarian::hal {
namespace {

class CountingDevice final : public HardwareComponent {
 public:
  CountingDevice() : HardwareComponent("counting device") {}
  int configured = 0, activated = 0, deactivated = 0, reads = 0, writes = 0;
  bool fail_configure = false;

 protected:
  void on_configure() override {
    if (fail_configure) throw SetupError("device not found");
    ++configured;
  }
  void on_activate() override { ++activated; }
  void on_deactivate() override { ++deactivated; }
  ReturnStatus on_read(Time, Duration) override {
    ++reads;
    return ReturnStatus::ok;
  }
  ReturnStatus on_write(Time, Duration) override {
    ++writes;
    return ReturnStatus::ok;
  }
};

const Time kNow{0.0};
const Duration kPeriod{0.002};

TEST(HardwareComponentTest, FollowsTheLifecycle) {
  CountingDevice device;
  EXPECT_EQ(device.state(), LifecycleState::unconfigured);
  EXPECT_EQ(device.read(kNow, kPeriod), ReturnStatus::error);
  EXPECT_EQ(device.write(kNow, kPeriod), ReturnStatus::error);
  device.configure();
  EXPECT_EQ(device.state(), LifecycleState::inactive);
  EXPECT_EQ(device.read(kNow, kPeriod), ReturnStatus::ok);      // state can be read before activation
  EXPECT_EQ(device.write(kNow, kPeriod), ReturnStatus::error);  // but nothing moves
  device.activate();
  EXPECT_EQ(device.state(), LifecycleState::active);
  EXPECT_EQ(device.write(kNow, kPeriod), ReturnStatus::ok);
  device.deactivate();
  device.deactivate();  // twice is harmless
  EXPECT_EQ(device.state(), LifecycleState::inactive);
  EXPECT_EQ(device.deactivated, 1);
  EXPECT_EQ(device.writes, 1);
  EXPECT_EQ(device.reads, 1);
}

TEST(HardwareComponentTest, TransitionsInTheWrongStateThrowSetupError) {
  CountingDevice device;
  EXPECT_THROW(device.activate(), SetupError);
  device.configure();
  EXPECT_THROW(device.configure(), SetupError);
  try {
    device.configure();
  } catch (const SetupError& e) {
    EXPECT_NE(std::string(e.what()).find("counting device"), std::string::npos);
  }
}

TEST(HardwareComponentTest, FailedConfigureStaysUnconfigured) {
  CountingDevice device;
  device.fail_configure = true;
  EXPECT_THROW(device.configure(), SetupError);
  EXPECT_EQ(device.state(), LifecycleState::unconfigured);
}

}  // namespace
}  // namespace librarian::hal
