#pragma once
/// Checks every type reducer's basis vector must pass (docs/model.md §5): ξ ≥ 0, Σ ξ = 1,
/// y = θᵀ ξ, and each ξ^l within the box any admissible firing vector allows.

#include <gtest/gtest.h>

#include <cmath>

#include "control/fuzzy/fuzzy_types.hpp"

namespace octosim::control::testing {

inline constexpr double kBasisSumTolerance = 1e-12;

inline void expect_valid_basis(const RuleVector& theta, const FiringIntervals& f, const RuleVector& xi,
                               double y, double tolerance) {
  const std::size_t m = f.size;
  double sum = 0.0, dot = 0.0, sum_lower = 0.0, sum_upper = 0.0;
  for (std::size_t l = 0; l < m; ++l) {
    EXPECT_GE(xi[l], 0.0) << "rule " << l;
    sum += xi[l];
    dot += theta[l] * xi[l];
    sum_lower += f.lower[l];
    sum_upper += f.upper[l];
  }
  EXPECT_NEAR(sum, 1.0, kBasisSumTolerance);
  EXPECT_NEAR(dot, y, tolerance);
  // ξ^l = w^l / Σ w with f̲ ≤ w ≤ f̄, so f̲^l / Σ f̄ ≤ ξ^l ≤ f̄^l / Σ f̲.
  for (std::size_t l = 0; l < m; ++l) {
    EXPECT_GE(xi[l], f.lower[l] / sum_upper * (1.0 - 1e-12)) << "rule " << l;
    if (sum_lower > 0.0) {
      EXPECT_LE(xi[l], f.upper[l] / sum_lower * (1.0 + 1e-12)) << "rule " << l;
    }
  }
}

}  // namespace octosim::control::testing
