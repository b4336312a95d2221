#include "control/fuzzy/karnik_mendel_reducer.hpp"

#include <gtest/gtest.h>

#include "unit/control/reducer_agreement.hpp"

namespace octosim::control {
namespace {

TEST(KarnikMendelReducerTest, AgreesWithBruteForceOnEveryCaseKind) {
  testing::expect_agrees_with_brute_force<KarnikMendelReducer>(2018);
}

TEST(KarnikMendelReducerTest, AgreesWithBruteForceAlongSlowlyDriftingConsequents) {
  testing::expect_agrees_along_a_slow_drift<KarnikMendelReducer>(11);
}

TEST(KarnikMendelReducerTest, NoFiringGivesZero) {
  testing::expect_zero_without_firing<KarnikMendelReducer>();
}

TEST(KarnikMendelReducerTest, SingleFiringRuleWithZeroLowerFiring) {
  // The degenerate start: the only weighted rule has f̲ = 0, so a switch point that leaves it at
  // f̲ has a zero denominator.
  FiringIntervals f;
  f.size = 3;
  f.upper = {0.0, 1.0, 0.0};
  RuleVector theta{}, xi{};
  theta[0] = -1.0;
  theta[1] = 0.1;
  theta[2] = 3.0;
  KarnikMendelReducer km;
  EXPECT_DOUBLE_EQ(km.reduce(Bound::left, theta, f, xi), 0.1);
  EXPECT_DOUBLE_EQ(xi[1], 1.0);
  EXPECT_DOUBLE_EQ(km.reduce(Bound::right, theta, f, xi), 0.1);
}

}  // namespace
}  // namespace octosim::control
