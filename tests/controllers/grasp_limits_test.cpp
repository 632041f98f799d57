#include "librarian/controllers/grasp_limits.h"

#include <gtest/gtest.h>

#include <cmath>

#include "librarian/common/error.h"

namespace librarian::controllers {
namespace {

TEST(GraspLimitsTest, ComeFromTheJawsAndThePayloadRefusal) {
  GraspParameters p;
  p.gripper.max_width = 0.1;
  p.limits.max_payload = 35.0;
  const GraspLimits limits = grasp_limits(p, 0.005, 1.0, 10.0);
  EXPECT_DOUBLE_EQ(limits.max_width, 0.095);
  EXPECT_DOUBLE_EQ(limits.max_mass, 3.5);
  // by default a tenth of the holding force is kept for the lift's acceleration
  EXPECT_NEAR(grasp_limits(p).max_mass, 0.9 * 35.0 / 9.81, 1e-12);
}

TEST(GraspLimitsTest, RejectsParametersThatMakeNoSense) {
  GraspParameters p;
  EXPECT_THROW(grasp_limits(p, 0.005, 0.9, 0.0), InputError);
  EXPECT_THROW(grasp_limits(p, p.gripper.max_width), InputError);
  EXPECT_THROW(grasp_limits(p, -0.001), InputError);
  EXPECT_THROW(grasp_limits(p, 0.005, 0.0), InputError);
  EXPECT_THROW(grasp_limits(p, 0.005, 1.2), InputError);
}

}  // namespace
}  // namespace librarian::controllers
