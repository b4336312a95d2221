#pragma once
/// Exact type reduction, (24)-(27), by one scan over every switch point: the fallback of the
/// default reducer, FixedPointReducer (controller.type_reduction = "fast",
/// control/fuzzy/fixed_point_reducer.hpp), where its iteration cannot settle.

#include "control/fuzzy/sorted_order.hpp"
#include "control/fuzzy/type_reducer.hpp"

namespace octosim::control {

/// Sorts θ by insertion from the previous step's order (SortedOrder), then evaluates every switch
/// point k = 0..M with running sums. For the left end, with the rules in ascending θ order and
/// Δ^l = f̄^l − f̲^l ≥ 0,
///   y_L(k) = (Σ_l f̲^l θ^l + Σ_{i<k} Δ^i θ^i) / (Σ_l f̲^l + Σ_{i<k} Δ^i),
/// so one pass of prefix sums gives all M + 1 candidates, (25). y_L(k) falls while θ_k < y_L(k)
/// and rises after [Karnik & Mendel 2001], so only its local minima need a division; all of
/// them are compared (not just the first), which keeps the result exact to rounding even when
/// rounding blurs a step. The right end is the left end of −θ: y_R(θ) = −y_L(−θ), with the same
/// ξ, (27). Each term of a numerator has its weight in the same denominator, which only ever adds
/// non-negative numbers: no cancellation, and a zero denominator (skipped) is exactly zero.
/// A few passes over 49 contiguous doubles after the sort; exact, not iterative.
class ScanReducer final : public TypeReducer {
 public:
  double reduce(Bound bound, const RuleVector& theta, const FiringIntervals& f, RuleVector& xi) override;

 private:
  SortedOrder order_;
};

}  // namespace octosim::control
