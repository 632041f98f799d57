#include "librarian/common/units.h"

#include <gtest/gtest.h>

#include <cmath>

namespace librarian::units {
namespace {

TEST(UnitsTest, ConversionsRoundAsTheExpressionsTheyReplace) {
  for (double x : {0.0, 1e-9, 0.3, 1.0, 30.0, 89.999, 180.0, -45.5}) {
    EXPECT_EQ(degrees(x), x * 180.0 / M_PI) << x;
    EXPECT_EQ(radians(x), x * M_PI / 180.0) << x;
  }
  EXPECT_EQ(kPi, M_PI);
  EXPECT_EQ(kDegreesPerRadian, 180.0 / M_PI);
}

TEST(UnitsTest, KnownAngles) {
  EXPECT_DOUBLE_EQ(degrees(kPi), 180.0);
  EXPECT_DOUBLE_EQ(radians(90.0), kPi / 2.0);
  EXPECT_NEAR(degrees(radians(37.25)), 37.25, 1e-12);
  static_assert(degrees(0.0) == 0.0);
}

}  // namespace
}  // namespace librarian::units
