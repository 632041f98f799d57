#include "librarian/controllers/grasp_failure.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace librarian::controllers {
namespace {

TEST(GraspFailureTest, EveryCodeHasItsOwnNameThatReadsBack) {
  std::set<std::string> names;
  for (int i = 0; i <= static_cast<int>(kLastGraspFailure); ++i) {
    const auto failure = static_cast<GraspFailure>(i);
    const std::string name = to_string(failure);
    EXPECT_NE(name, "unknown") << i;
    EXPECT_TRUE(names.insert(name).second) << name << " is used twice";
    EXPECT_EQ(grasp_failure_from_string(name), failure) << name;
  }
  EXPECT_EQ(names.size(), 28U);
  EXPECT_EQ(grasp_failure_from_string("Force limit"), std::nullopt);
  EXPECT_EQ(grasp_failure_from_string(""), std::nullopt);
}

TEST(GraspFailureTest, RefusalsAndSafetyLimitsAreTheirOwnKinds) {
  EXPECT_TRUE(is_refusal(GraspFailure::refused_too_wide));
  EXPECT_TRUE(is_refusal(GraspFailure::refused_too_heavy));
  EXPECT_TRUE(is_refusal(GraspFailure::refused_out_of_reach));
  EXPECT_FALSE(is_refusal(GraspFailure::label_wider_than_book));
  EXPECT_FALSE(is_refusal(GraspFailure::none));
  for (GraspFailure f : {GraspFailure::force_limit, GraspFailure::torque_limit, GraspFailure::joint_limit,
                         GraspFailure::velocity_limit}) {
    EXPECT_TRUE(is_safety_limit(f)) << to_string(f);
    EXPECT_FALSE(is_refusal(f)) << to_string(f);
  }
  EXPECT_FALSE(is_safety_limit(GraspFailure::phase_timeout));
  EXPECT_FALSE(is_safety_limit(GraspFailure::none));
}

}  // namespace
}  // namespace librarian::controllers
