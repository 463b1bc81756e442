#include <gtest/gtest.h>

#include <cmath>

#include "CutJoint_WarmStart.hpp"

using catena::cutjoint::HoldExtrapolator;

// A hold of order k reproduces a polynomial of degree k exactly.
TEST(HoldExtrapolator, ReproducesPolynomialsOfItsOrder)
{
  auto f = [](double t) { return std::vector<double>{1.0 + 2.0 * t - 0.5 * t * t, -3.0 * t}; };
  for (int order : {0, 1, 2}) {
    HoldExtrapolator h(order);
    for (double t : {0.0, 0.1, 0.25}) h.record(t, f(t));
    std::vector<double> x(2);
    h.predict(0.4, x);
    const auto exact = f(0.4);
    if (order == 2) {
      EXPECT_NEAR(x[0], exact[0], 1e-13);
    } else if (order == 1) {
      // linear through t = 0.1, 0.25: the quadratic term is missed
      const double lin = f(0.25)[0] + (f(0.25)[0] - f(0.1)[0]) / 0.15 * 0.15;
      EXPECT_NEAR(x[0], lin, 1e-13);
      EXPECT_NEAR(x[1], exact[1], 1e-13);
    } else {
      EXPECT_NEAR(x[0], f(0.25)[0], 0.0);
    }
  }
}

TEST(HoldExtrapolator, RejectedStepsAndResets)
{
  HoldExtrapolator h(1);
  h.record(0.0, {0.0});
  h.record(1.0, {1.0});
  h.record(0.5, {10.0});  // a step back in time drops the later solution
  EXPECT_EQ(h.size(), 2);
  std::vector<double> x(1);
  h.predict(1.0, x);
  EXPECT_NEAR(x[0], 20.0, 1e-12);
  h.reset();
  h.predict(1.0, x);
  EXPECT_DOUBLE_EQ(x[0], 10.0);
  EXPECT_THROW(HoldExtrapolator(3), std::invalid_argument);
}
