#pragma once
/// The agreement test every exact reducer runs: ≥ 10 000 seeded cases of every kind, each end,
/// against BruteForceReducer, with a fresh reducer and with one whose warm-started order was left
/// by the previous (unrelated) case.

#include <gtest/gtest.h>

#include <random>

#include "control/fuzzy/brute_force_reducer.hpp"
#include "unit/control/reduction_cases.hpp"
#include "unit/control/reduction_checks.hpp"

namespace octosim::control::testing {

inline constexpr int kAgreementCases = 12000;

template <class Reducer>
void expect_agrees_with_brute_force(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  BruteForceReducer reference;
  Reducer persistent_l, persistent_r;
  RuleVector xi_ref{}, xi{};
  std::array<int, kCaseKinds> per_kind{};
  std::array<int, kMaxRules + 1> per_size{};
  for (int i = 0; i < kAgreementCases; ++i) {
    const ReductionCase c = make_case(rng, i);
    ++per_kind[static_cast<std::size_t>(i % kCaseKinds)];
    ++per_size[c.f.size];
    for (Bound b : {Bound::left, Bound::right}) {
      const RuleVector& theta = b == Bound::left ? c.theta_l : c.theta_r;
      const double tol = agreement_tolerance(theta, c.f.size);
      const double expected = reference.reduce(b, theta, c.f, xi_ref);
      Reducer fresh;
      const double y_fresh = fresh.reduce(b, theta, c.f, xi);
      ASSERT_NEAR(y_fresh, expected, tol) << c.kind << " case " << i << " M=" << c.f.size;
      expect_valid_basis(theta, c.f, xi, y_fresh, tol);
      Reducer& warm = b == Bound::left ? persistent_l : persistent_r;
      const double y_warm = warm.reduce(b, theta, c.f, xi);
      ASSERT_NEAR(y_warm, expected, tol) << c.kind << " case " << i << " (warm) M=" << c.f.size;
      expect_valid_basis(theta, c.f, xi, y_warm, tol);
      if (::testing::Test::HasFailure()) return;
    }
  }
  for (int n : per_kind) EXPECT_GE(n, kAgreementCases / kCaseKinds);
  for (std::size_t m = 1; m <= kMaxRules; ++m) EXPECT_GT(per_size[m], 0) << "M=" << m << " never drawn";
}

/// θ drifting as under the adaptive laws (small steps, so the warm order is mostly right but
/// neighbours keep swapping), firing from a moving input: the control-loop situation.
template <class Reducer>
void expect_agrees_along_a_slow_drift(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> step(0.0, 0.02);
  const It2TskFls fls({3.0, 2.0}, Footprint{});
  BruteForceReducer reference;
  Reducer left, right;
  RuleVector theta_l{}, theta_r{}, xi_ref{}, xi{};
  for (std::size_t l = 0; l < kMaxRules; ++l) theta_l[l] = theta_r[l] = 0.1 * step(rng);
  FiringIntervals f;
  for (int t = 0; t < 3000; ++t) {
    fls.fire(2.5 * std::sin(0.003 * t), 1.5 * std::cos(0.005 * t), f);
    for (std::size_t l = 0; l < kMaxRules; ++l) {
      theta_l[l] += step(rng);
      theta_r[l] += step(rng);
    }
    const double tol_l = agreement_tolerance(theta_l, f.size), tol_r = agreement_tolerance(theta_r, f.size);
    ASSERT_NEAR(left.reduce(Bound::left, theta_l, f, xi), reference.reduce(Bound::left, theta_l, f, xi_ref),
                tol_l)
        << "step " << t;
    ASSERT_NEAR(right.reduce(Bound::right, theta_r, f, xi),
                reference.reduce(Bound::right, theta_r, f, xi_ref), tol_r)
        << "step " << t;
  }
}

template <class Reducer>
void expect_zero_without_firing() {
  Reducer reducer;
  FiringIntervals f;
  RuleVector theta{}, xi{};
  theta.fill(2.0);
  for (std::size_t m : {std::size_t{1}, std::size_t{7}, kMaxRules}) {
    f.size = m;
    xi.fill(5.0);
    EXPECT_EQ(reducer.reduce(Bound::left, theta, f, xi), 0.0);
    EXPECT_EQ(reducer.reduce(Bound::right, theta, f, xi), 0.0);
    for (std::size_t l = 0; l < m; ++l) EXPECT_EQ(xi[l], 0.0);
  }
}

}  // namespace octosim::control::testing
