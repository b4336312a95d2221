#include "control/fuzzy/fixed_point_reducer.hpp"

#include <gtest/gtest.h>

#include <random>

#include "control/fuzzy/brute_force_reducer.hpp"
#include "unit/control/reducer_agreement.hpp"

namespace octosim::control {
namespace {

TEST(FixedPointReducerTest, AgreesWithBruteForceOnEveryCaseKind) {
  testing::expect_agrees_with_brute_force<FixedPointReducer>(49);
}

TEST(FixedPointReducerTest, AgreesWithBruteForceAlongSlowlyDriftingConsequents) {
  testing::expect_agrees_along_a_slow_drift<FixedPointReducer>(7);
}

TEST(FixedPointReducerTest, CrispFiringIsTheWeightedMean) {
  // A type-1 firing (lower = upper, flagged crisp) skips the switch point; brute force, which
  // ignores the flag, still tries every one.
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  BruteForceReducer reference;
  FixedPointReducer left, right;
  RuleVector theta{}, xi{}, xi_ref{};
  for (int n = 0; n < 2000; ++n) {
    FiringIntervals f;
    f.size = 1 + rng() % kMaxRules;
    f.crisp = true;
    for (std::size_t l = 0; l < f.size; ++l) {
      f.upper[l] = f.lower[l] = u(rng) < 0.2 ? 0.0 : u(rng);
      theta[l] = 10.0 * (u(rng) - 0.5);
    }
    f.upper[0] = f.lower[0] = 0.5;  // something fires
    for (Bound b : {Bound::left, Bound::right}) {
      const double expected = reference.reduce(b, theta, f, xi_ref);
      FixedPointReducer& r = b == Bound::left ? left : right;
      ASSERT_NEAR(r.reduce(b, theta, f, xi), expected, 1e-12 * 5.0);
      for (std::size_t l = 0; l < f.size; ++l) ASSERT_NEAR(xi[l], xi_ref[l], 1e-14);
    }
  }
}

TEST(FixedPointReducerTest, NoFiringGivesZero) {
  testing::expect_zero_without_firing<FixedPointReducer>();
}

TEST(FixedPointReducerTest, WarmStartFromAFarValueStillConverges) {
  // The previous step's y was far from this step's answer: the iteration walks there.
  FiringIntervals f;
  f.size = 4;
  f.upper = {1.0, 0.5, 0.25, 1.0};
  f.lower = {0.64, 0.32, 0.16, 0.64};
  RuleVector theta{}, xi{};
  theta[0] = 100.0, theta[1] = 101.0, theta[2] = 102.0, theta[3] = 103.0;
  FixedPointReducer r;
  RuleVector far{};
  far[0] = -1e6, far[1] = -1e6 + 1, far[2] = -1e6 + 2, far[3] = -1e6 + 3;
  r.reduce(Bound::left, far, f, xi);
  const double y = r.reduce(Bound::left, theta, f, xi);
  // Optimal switch point k = 1 or 2 by hand: y(k) for k = 0..4.
  double best = 1e300;
  for (int k = 0; k <= 4; ++k) {
    double n = 0, d = 0;
    for (int l = 0; l < 4; ++l) {
      const double w = l < k ? f.upper[l] : f.lower[l];
      n += w * theta[l];
      d += w;
    }
    best = std::min(best, n / d);
  }
  EXPECT_NEAR(y, best, 1e-12 * 103);
  double dot = 0, sum = 0;
  for (int l = 0; l < 4; ++l) dot += xi[l] * theta[l], sum += xi[l];
  EXPECT_NEAR(dot, y, 1e-12 * 103);
  EXPECT_NEAR(sum, 1.0, 1e-15);
}

}  // namespace
}  // namespace octosim::control
