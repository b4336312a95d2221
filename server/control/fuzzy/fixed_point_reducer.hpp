#pragma once
/// Exact type reduction, (24)-(27), as the Karnik–Mendel fixed point found without sorting and
/// warm-started from the previous step (controller.type_reduction = "fast").

#include <array>

#include "control/fuzzy/rule_passes.hpp"
#include "control/fuzzy/scan_reducer.hpp"
#include "control/fuzzy/type_reducer.hpp"

namespace octosim::control {

/// y_L is the unique fixed point of
///   y = Σ_l w_l(y) θ^l / Σ_l w_l(y),   w_l(y) = f̄^l if θ^l < y, f̲^l otherwise
/// [Karnik & Mendel 2001]: a rule below y takes its upper firing, one above its lower, which is
/// the optimal switch point of (25) read as a partition of the rules by θ instead of an index
/// into their sorted order. (A rule with θ^l = y does not change y either way.) y_R is the same
/// with the roles of f̄ and f̲ swapped, (27). Each iteration is one branch-free pass over the
/// rules (rule_passes::partition) that also finds the nearest θ on either side of y: when the
/// new y falls between them it induces the same partition, so it
/// is the fixed point, and no second pass is needed to check. The consequents change little
/// between control steps, so starting from the previous step's y usually settles in that one
/// pass. Where a partition's denominator is zero (no firing on the chosen side), or rounding
/// leaves a rule's side undecidable, the exact scan (ScanReducer) answers instead. A crisp
/// firing (type-1) needs no switch point: the first pass's weighted mean is the answer.
class FixedPointReducer final : public TypeReducer {
 public:
  double reduce(Bound bound, const RuleVector& theta, const FiringIntervals& f, RuleVector& xi) override;

  /// The four reductions of one subsystem, which share their firing (F̂: θ_FL left, θ_FR right;
  /// ĝ: θ_gL left, θ_gR right, (29)-(30)), each with its own reducer: one call makes the four
  /// passes, and when each settles from its warm start, the usual case in flight, that is all;
  /// the others go on in reduce(). Returns ξ_k = scale[k] · weights[k], left unnormalised because
  /// the adaptive laws can fold the scale into their rate instead of making a pass to apply it.
  /// `pending`, if given, are the four laws' steps from the last control step (on these θ and
  /// weights), applied in the same passes.
  static void reduce_four(std::array<FixedPointReducer, 4>& reducers, const std::array<Bound, 4>& bounds,
                          const std::array<const RuleVector*, 4>& theta, const FiringIntervals& f,
                          std::array<double, 4>& y, std::array<double, 4>& scale,
                          std::array<RuleVector, 4>& weights, const rule_passes::LawSlot* pending = nullptr);

 private:
  double remember(double y);
  /// The iteration from y; the exact scan if it cannot settle.
  double settle_from(double y, Bound bound, const RuleVector& theta, const FiringIntervals& f,
                     RuleVector& xi);
  double exact(Bound bound, const RuleVector& theta, const FiringIntervals& f, RuleVector& xi);

  double previous_ = 0.0;
  bool warm_ = false;
  ScanReducer fallback_;
};

}  // namespace octosim::control
