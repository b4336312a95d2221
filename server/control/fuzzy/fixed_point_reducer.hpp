#pragma once
/// Exact type reduction, (24)-(27), as the Karnik–Mendel fixed point found without sorting and
/// warm-started from the previous step (controller.type_reduction = "fast").

#include "control/fuzzy/scan_reducer.hpp"
#include "control/fuzzy/type_reducer.hpp"

namespace octosim::control {

/// y_L is the unique fixed point of
///   y = Σ_l w_l(y) θ^l / Σ_l w_l(y),   w_l(y) = f̄^l if θ^l < y, f̲^l otherwise
/// [Karnik & Mendel 2001]: a rule below y takes its upper firing, one above its lower, which is
/// the optimal switch point of (25) read as a partition of the rules by θ instead of an index
/// into their sorted order. (A rule with θ^l = y does not change y either way.) y_R is the same
/// with the roles of f̄ and f̲ swapped, (27). Each iteration is one branch-free pass over the
/// 49 rules (compare, select, two multiply-adds), with no sort; the iteration stops when the
/// new y induces the partition the old one did, which makes it the fixed point. The consequents
/// change little between control steps, so starting from the previous step's y converges in
/// one or two passes. Where a partition's denominator is zero (no firing on the chosen side),
/// or rounding makes the iteration cycle, the exact scan (ScanReducer) answers instead.
class FixedPointReducer final : public TypeReducer {
 public:
  double reduce(Bound bound, const RuleVector& theta, const FiringIntervals& f, RuleVector& xi) override;

 private:
  double previous_ = 0.0;
  bool warm_ = false;
  ScanReducer fallback_;
};

}  // namespace octosim::control
