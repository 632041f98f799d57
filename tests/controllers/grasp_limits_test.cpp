#include "librarian/controllers/grasp_limits.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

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

TEST(GraspLimitsTest, RefusesABookTooWideBeforeTheAttempt) {
  const GraspLimits limits{0.095, 3.5};
  const auto reason = refusal_reason({0.11, 1.0}, limits);
  ASSERT_TRUE(reason);
  EXPECT_NE(reason->find("110 mm wide"), std::string::npos) << *reason;
  EXPECT_NE(reason->find("at most 95 mm"), std::string::npos) << *reason;
}

TEST(GraspLimitsTest, RefusesABookTooHeavyBeforeTheAttempt) {
  const GraspLimits limits{0.095, 3.5};
  const auto reason = refusal_reason({0.05, 4.2}, limits);
  ASSERT_TRUE(reason);
  EXPECT_NE(reason->find("4.20 kg"), std::string::npos) << *reason;
}

TEST(GraspLimitsTest, AttemptsABookWithinTheLimitsOrNotRecorded) {
  const GraspLimits limits{0.095, 3.5};
  EXPECT_FALSE(refusal_reason({0.095, 3.5}, limits));
  EXPECT_FALSE(refusal_reason({0.02, 0.3}, limits));
  EXPECT_FALSE(refusal_reason({}, limits));
  // only what is recorded counts: an unrecorded weight does not hide a known width
  EXPECT_TRUE(refusal_reason({0.2, std::nullopt}, limits));
  EXPECT_TRUE(refusal_reason({std::nullopt, 9.0}, limits));
}

TEST(GraspLimitsTest, RejectsDescriptionsAndParametersThatMakeNoSense) {
  const GraspLimits limits{0.095, 3.5};
  EXPECT_THROW(refusal_reason({-0.01, 1.0}, limits), InputError);
  EXPECT_THROW(refusal_reason({0.01, 0.0}, limits), InputError);
  EXPECT_THROW(refusal_reason({std::numeric_limits<double>::quiet_NaN(), 1.0}, limits), InputError);
  GraspParameters p;
  EXPECT_THROW(grasp_limits(p, 0.005, 0.9, 0.0), InputError);
  EXPECT_THROW(grasp_limits(p, p.gripper.max_width), InputError);
  EXPECT_THROW(grasp_limits(p, -0.001), InputError);
  EXPECT_THROW(grasp_limits(p, 0.005, 0.0), InputError);
  EXPECT_THROW(grasp_limits(p, 0.005, 1.2), InputError);
}

}  // namespace
}  // namespace librarian::controllers
