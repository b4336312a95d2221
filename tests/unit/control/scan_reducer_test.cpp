#include "control/fuzzy/scan_reducer.hpp"

#include <gtest/gtest.h>

#include "unit/control/reducer_agreement.hpp"

namespace octosim::control {
namespace {

TEST(ScanReducerTest, AgreesWithBruteForceOnEveryCaseKind) {
  testing::expect_agrees_with_brute_force<ScanReducer>(49);
}

TEST(ScanReducerTest, AgreesWithBruteForceAlongSlowlyDriftingConsequents) {
  testing::expect_agrees_along_a_slow_drift<ScanReducer>(7);
}

TEST(ScanReducerTest, NoFiringGivesZero) {
  testing::expect_zero_without_firing<ScanReducer>();
}

TEST(ScanReducerTest, TypeOneFiringCollapsesTheInterval) {
  // f̲ = f̄: every switch point gives the same weighted mean, y_L = y_R = Σ f θ / Σ f.
  FiringIntervals f;
  f.size = 3;
  f.lower = f.upper = {0.5, 1.0, 0.25};
  RuleVector theta{}, xi{};
  theta[0] = 1.0;
  theta[1] = -2.0;
  theta[2] = 4.0;
  const double mean = (0.5 - 2.0 + 1.0) / 1.75;
  ScanReducer left, right;
  EXPECT_NEAR(left.reduce(Bound::left, theta, f, xi), mean, 1e-15);
  EXPECT_NEAR(right.reduce(Bound::right, theta, f, xi), mean, 1e-15);
}

}  // namespace
}  // namespace octosim::control
