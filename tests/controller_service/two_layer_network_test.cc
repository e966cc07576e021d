#include "controller_service/two_layer_network.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace armloop::controller {
namespace {

// A 2-input, 2-hidden-unit network whose forward pass is easy by hand.
using Tiny = TwoLayerNetwork<2, 2>;

Tiny tiny_network() {
  Tiny net;
  net.w1 << 1.0, -1.0,  // X_1 = a_1 - a_2
      2.0, 0.0;         // X_2 = 2 a_1
  net.w2 << 2.0, -1.0;
  return net;
}

TEST(TwoLayerNetworkTest, ForwardPassMatchesAHandComputation) {
  const Tiny net = tiny_network();
  const Tiny::Input a(1.0, 1.0);
  // X = (1 - 1, 2·1) = (0, 2); f = (σ(0), σ(2)) = (0.5, 0.8807970779778823);
  // y = 2·0.5 - 1·σ(2) = 1 - σ(2) = σ(-2) = 0.1192029220221176.
  Tiny::Hidden f;
  const double y = net.forward(a, f);
  EXPECT_NEAR(f[0], 0.5, 1e-15);
  EXPECT_NEAR(f[1], 0.8807970779778823, 1e-15);
  EXPECT_NEAR(y, 0.1192029220221176, 1e-15);
}

TEST(TwoLayerNetworkTest, InputDerivativeMatchesAHandComputation) {
  const Tiny net = tiny_network();
  Tiny::Hidden f;
  net.forward(Tiny::Input(1.0, 1.0), f);
  // f(1 - f) = (0.25, σ(2)σ(-2) = 0.10499358540350649).
  // ∂y/∂a_1 = 2·0.25·1 + (-1)·0.10499358540350649·2 = 0.290012829192987;
  // ∂y/∂a_2 = 2·0.25·(-1) + (-1)·0.10499358540350649·0 = -0.5.
  EXPECT_NEAR(net.input_derivative(f, 0), 0.290012829192987, 1e-15);
  EXPECT_NEAR(net.input_derivative(f, 1), -0.5, 1e-15);
}

TEST(TwoLayerNetworkTest, InputDerivativeMatchesACentralFiniteDifference) {
  // The network's sizes (8 inputs, 10 hidden units), random weights and inputs of order 1 so the
  // sigmoids are neither linear nor saturated. Central difference with h = 1e-5: truncation
  // ~h²/6 |y'''| ~ 1e-11 and round-off ~ε|y|/h ~ 1e-11, so 1e-7 relative has ample margin.
  using Net = TwoLayerNetwork<8, 10>;
  std::mt19937_64 rng(42);
  for (int trial = 0; trial < 5; ++trial) {
    Net net;
    net.randomize(rng, 1.0);
    std::uniform_real_distribution<double> input(-1.5, 1.5);
    Net::Input a;
    for (int r = 0; r < Net::kInputs; ++r) a[r] = input(rng);
    Net::Hidden f;
    net.forward(a, f);
    for (int r = 0; r < Net::kInputs; ++r) {
      constexpr double h = 1e-5;
      Net::Input plus = a, minus = a;
      plus[r] += h;
      minus[r] -= h;
      Net::Hidden scratch;
      const double fd = (net.forward(plus, scratch) - net.forward(minus, scratch)) / (2.0 * h);
      const double analytic = net.input_derivative(f, r);
      EXPECT_NEAR(analytic, fd, 1e-7 * std::max(1.0, std::abs(fd)))
          << "trial " << trial << ", input " << r;
    }
  }
}

TEST(TwoLayerNetworkTest, RandomizeStaysWithinTheScale) {
  using Net = TwoLayerNetwork<8, 10>;
  constexpr double s = 0.1;
  std::mt19937_64 rng(7);
  Net net;
  net.randomize(rng, s);
  EXPECT_LE(net.w1.cwiseAbs().maxCoeff(), s);
  EXPECT_LE(net.w2.cwiseAbs().maxCoeff(), s);
  // 90 draws from U(-0.1, 0.1): they spread over the interval (not all zero, not one value).
  EXPECT_GT(net.w1.maxCoeff() - net.w1.minCoeff(), s);
  EXPECT_TRUE(net.all_finite());
}

TEST(TwoLayerNetworkTest, RandomizeIsDeterministicForASeed) {
  using Net = TwoLayerNetwork<8, 10>;
  std::mt19937_64 rng_a(123), rng_b(123), rng_c(124);
  Net a, b, c;
  a.randomize(rng_a, 0.1);
  b.randomize(rng_b, 0.1);
  c.randomize(rng_c, 0.1);
  EXPECT_EQ(a.w1, b.w1);
  EXPECT_EQ(a.w2, b.w2);
  EXPECT_NE(a.w1, c.w1);  // another seed, other weights
}

TEST(TwoLayerNetworkTest, AllFiniteDetectsANonFiniteWeight) {
  Tiny net = tiny_network();
  EXPECT_TRUE(net.all_finite());
  net.w1(1, 0) = std::nan("");
  EXPECT_FALSE(net.all_finite());
  net = tiny_network();
  net.w2[1] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(net.all_finite());
}

}  // namespace
}  // namespace armloop::controller
