#include "plant_service/divergence.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace armloop::plant {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Divergence, AStateWithinTheBoundsIsNot) {
  const double q[] = {-99.0, 100.0}, qdot[] = {199.0, -200.0};  // the bounds themselves pass
  EXPECT_FALSE(find_divergence({}, 2, q, qdot, 7));
}

TEST(Divergence, NamesTheFirstJointBaseToTipAndQBeforeQdot) {
  const double q[] = {0.0, 101.0, 0.0}, qdot[] = {0.0, 500.0, 0.0};
  const auto d = find_divergence({}, 3, q, qdot, 42);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->step, 42u);
  EXPECT_EQ(d->joint, 2);
  EXPECT_FALSE(d->rate);
  EXPECT_EQ(d->value, 101.0);
  EXPECT_EQ(d->describe({}), "joint 2 at step 42: q = 101 rad (bound 100)");
}

TEST(Divergence, NonFiniteValuesDivergeWhateverTheBounds) {
  const DivergenceBounds wide{1e300, 1e300};
  for (const double bad : {kNaN, kInf, -kInf}) {
    const double q[] = {0.0, 0.0}, qdot[] = {0.0, bad};
    const auto d = find_divergence(wide, 2, q, qdot, 3);
    ASSERT_TRUE(d) << bad;
    EXPECT_EQ(d->joint, 2);
    EXPECT_TRUE(d->rate);
    EXPECT_EQ(std::isnan(d->value), std::isnan(bad));
  }
}

TEST(Divergence, OnlyTheFirstNJointsAreLookedAt) {
  const double q[] = {0.0, kNaN}, qdot[] = {0.0, kNaN};
  EXPECT_FALSE(find_divergence({}, 1, q, qdot, 0));
}

TEST(Divergence, TheScenariosBoundsApply) {
  const DivergenceBounds tight{1.0, 2.0};
  const double q[] = {0.5}, qdot[] = {-2.5};
  const auto d = find_divergence(tight, 1, q, qdot, 9);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->describe(tight), "joint 1 at step 9: qdot = -2.5 rad/s (bound 2)");
}

}  // namespace
}  // namespace armloop::plant
