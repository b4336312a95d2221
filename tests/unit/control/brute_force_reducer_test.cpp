#include "control/fuzzy/brute_force_reducer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>

#include "unit/control/reduction_cases.hpp"
#include "unit/control/reduction_checks.hpp"

namespace octosim::control {
namespace {

using testing::agreement_tolerance;
using testing::expect_valid_basis;
using testing::make_case;

/// The definition itself: the extreme of Σ w θ / Σ w over every vertex w ∈ {f̲, f̄}^M of the
/// firing box (a linear-fractional function of w reaches its extremes at vertices).
double vertex_extreme(Bound bound, const RuleVector& theta, const FiringIntervals& f) {
  const std::size_t m = f.size;
  double best = bound == Bound::left ? std::numeric_limits<double>::infinity()
                                     : -std::numeric_limits<double>::infinity();
  for (unsigned mask = 0; mask < (1u << m); ++mask) {
    double num = 0.0, den = 0.0;
    for (std::size_t l = 0; l < m; ++l) {
      const double w = (mask >> l) & 1u ? f.upper[l] : f.lower[l];
      num += w * theta[l];
      den += w;
    }
    if (den == 0.0) continue;
    best = bound == Bound::left ? std::min(best, num / den) : std::max(best, num / den);
  }
  return best;
}

class BruteForceReducerTest : public ::testing::Test {
 protected:
  BruteForceReducer reducer_;
  RuleVector xi_{};
};

TEST_F(BruteForceReducerTest, MatchesEveryVertexOfTheFiringBox) {
  std::mt19937_64 rng(20180401);
  int checked = 0;
  for (int i = 0; checked < 3000; ++i) {
    testing::ReductionCase c = make_case(rng, i);
    if (c.f.size > 12) continue;  // 2^M vertices
    ++checked;
    for (Bound b : {Bound::left, Bound::right}) {
      const RuleVector& theta = b == Bound::left ? c.theta_l : c.theta_r;
      const double tol = agreement_tolerance(theta, c.f.size);
      const double y = reducer_.reduce(b, theta, c.f, xi_);
      ASSERT_NEAR(y, vertex_extreme(b, theta, c.f), tol) << c.kind << " M=" << c.f.size;
      expect_valid_basis(theta, c.f, xi_, y, tol);
    }
  }
}

TEST_F(BruteForceReducerTest, OneRuleGivesItsConsequent) {
  FiringIntervals f;
  f.size = 1;
  f.lower[0] = 0.0;  // k = 0 has a zero denominator and must be skipped
  f.upper[0] = 0.3;
  RuleVector theta{};
  theta[0] = -4.25;
  EXPECT_EQ(reducer_.reduce(Bound::left, theta, f, xi_), -4.25);
  EXPECT_EQ(xi_[0], 1.0);
  EXPECT_EQ(reducer_.reduce(Bound::right, theta, f, xi_), -4.25);
}

TEST_F(BruteForceReducerTest, TwoRulesClosedForm) {
  // θ = (0, 1), f = ([1, 2], [1, 2]): y_L puts f̄ on θ = 0: 1/3; y_R puts f̄ on θ = 1: 2/3.
  FiringIntervals f;
  f.size = 2;
  f.lower = {1.0, 1.0};
  f.upper = {2.0, 2.0};
  RuleVector theta{};
  theta[1] = 1.0;
  EXPECT_DOUBLE_EQ(reducer_.reduce(Bound::left, theta, f, xi_), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(xi_[0], 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(reducer_.reduce(Bound::right, theta, f, xi_), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(xi_[1], 2.0 / 3.0);
}

TEST_F(BruteForceReducerTest, NoFiringGivesZero) {
  FiringIntervals f;
  f.size = 5;
  RuleVector theta{};
  theta.fill(3.0);
  xi_.fill(7.0);
  EXPECT_EQ(reducer_.reduce(Bound::left, theta, f, xi_), 0.0);
  for (std::size_t l = 0; l < f.size; ++l) EXPECT_EQ(xi_[l], 0.0);
}

}  // namespace
}  // namespace octosim::control
