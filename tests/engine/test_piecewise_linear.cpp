// The piecewise-linear curve: exact on its points, linear between them, held at its ends; `bracket` as the
// bisection it is against a linear scan.
#include "engine/piecewise_linear.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace cohesim {
namespace {

TEST(PiecewiseLinear, IsExactOnItsPointsLinearBetweenAndHeldOutside) {
  const std::vector<double> x{0.0, 0.1, 0.3, 0.7}, y{1.0, 3.0, -1.0, 0.1};
  for (size_t i = 0; i < x.size(); ++i) EXPECT_EQ(piecewise_linear(x, y, x[i]), y[i]);  // bit for bit
  EXPECT_NEAR(piecewise_linear(x, y, 0.05), 2.0, 1e-15);
  EXPECT_NEAR(piecewise_linear(x, y, 0.2), 1.0, 1e-15);
  EXPECT_NEAR(piecewise_linear(x, y, 0.6), -1.0 + 1.1 * 0.75, 1e-15);
  EXPECT_EQ(piecewise_linear(x, y, -5.0), 1.0);
  EXPECT_EQ(piecewise_linear(x, y, 5.0), 0.1);
  EXPECT_EQ(piecewise_linear({2.0}, {7.0}, 0.0), 7.0);  // a single point: a constant
}

TEST(PiecewiseLinear, BracketFindsTheIntervalALinearScanFinds) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> x{0.0};
  for (int i = 1; i < 37; ++i) x.push_back(x.back() + 0.01 + u(rng));
  for (int trial = 0; trial < 2000; ++trial) {
    const double at = -1.0 + (x.back() + 2.0) * u(rng);
    size_t lo = 0;
    while (lo + 2 < x.size() && at > x[lo + 1]) ++lo;
    const double f = std::clamp((at - x[lo]) / (x[lo + 1] - x[lo]), 0.0, 1.0);
    const Bracket b = bracket(x, at);
    ASSERT_EQ(b.hi, b.lo + 1);
    // At an interior point either neighbouring interval holds it; the value is the same.
    ASSERT_NEAR(x[b.lo] + b.f * (x[b.hi] - x[b.lo]), x[lo] + f * (x[lo + 1] - x[lo]), 1e-12) << at;
    ASSERT_GE(b.f, 0.0);
    ASSERT_LE(b.f, 1.0);
  }
}

TEST(PiecewiseLinear, AFlatStretchOfAbscissaeDividesByNothing) {
  // A cumulative distribution with zero weight in the middle: its inverse jumps across the flat stretch.
  const std::vector<double> cdf{0.0, 0.5, 0.5, 0.5, 1.0}, grid{0.0, 1.0, 2.0, 3.0, 4.0};
  EXPECT_EQ(piecewise_linear(cdf, grid, 0.5), 1.0);
  EXPECT_NEAR(piecewise_linear(cdf, grid, 0.75), 3.5, 1e-15);
  EXPECT_TRUE(std::isfinite(piecewise_linear(cdf, grid, 0.25)));
}

}  // namespace
}  // namespace cohesim
