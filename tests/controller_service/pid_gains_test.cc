#include "controller_service/pid_gains.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/errors.h"

namespace armloop::controller {
namespace {

TEST(PidGainsTest, TriplePoleGainsForThePaperJointOne) {
  // J = 10 kg·m², ω = 20 rad/s, dt = 0.002 s:
  //   K1 = -3 J ω² = -3·10·400 = -12000
  //   K2 = -J ω³ dt = -10·8000·0.002 = -160
  //   K3 = -3 J ω / dt = -3·10·20 / 0.002 = -300000
  const PidGains k = triple_pole_gains(10.0, 20.0, 0.002);
  EXPECT_NEAR(k[0], -12000.0, 1e-9);
  EXPECT_NEAR(k[1], -160.0, 1e-12);
  EXPECT_NEAR(k[2], -300000.0, 1e-6);
}

TEST(PidGainsTest, GainsScaleLinearlyWithInertia) {
  const PidGains k10 = triple_pole_gains(10.0, 20.0, 0.002);
  const PidGains k2 = triple_pole_gains(2.0, 20.0, 0.002);
  EXPECT_LT((k10 - 5.0 * k2).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(PidGainsTest, PaperNominalInertias) {
  EXPECT_EQ(kPaperNominalInertia[0], 10.0);
  EXPECT_EQ(kPaperNominalInertia[1], 2.0);
}

TEST(PidGainsTest, RejectsBadInputs) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double bad : {0.0, -1.0, nan, inf, -inf}) {
    EXPECT_THROW(triple_pole_gains(bad, 20.0, 0.002), ConfigError) << "J = " << bad;
    EXPECT_THROW(triple_pole_gains(10.0, bad, 0.002), ConfigError) << "omega = " << bad;
    EXPECT_THROW(triple_pole_gains(10.0, 20.0, bad), ConfigError) << "dt = " << bad;
  }
}

}  // namespace
}  // namespace armloop::controller
