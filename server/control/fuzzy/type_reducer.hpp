#pragma once
/// Centre-of-sets type reduction of a zero-order TSK IT2 FLS, (24)-(27)
/// (docs/model.md §5, controller.type_reduction).

#include <memory>

#include "control/controller_config.hpp"
#include "control/fuzzy/fuzzy_types.hpp"

namespace octosim::control {

/// Computes one end of the type-reduced set. With the consequents θ sorted ascending and the
/// switch point k ∈ {0, …, M} (k = 0 and k = M allowed, so M = 1 works):
///   y_L = min_k (Σ_{l≤k} f̄^l θ^l + Σ_{l>k} f̲^l θ^l) / (Σ_{l≤k} f̄^l + Σ_{l>k} f̲^l)   (24)-(25)
///   y_R = max_k (Σ_{l≤k} f̲^l θ^l + Σ_{l>k} f̄^l θ^l) / (Σ_{l≤k} f̲^l + Σ_{l>k} f̄^l)   (26)-(27)
/// where a k whose denominator is 0 is skipped. Also returns the fuzzy basis vector ξ, the
/// firing vector chosen at the optimal k divided by its sum, in rule order (as θ is adapted), so
/// that y = θᵀ ξ. At ties ξ is not unique; any optimal one may be returned.
///
/// If no rule fires (every f̄ is 0) the set is empty: the result is 0 and ξ = 0.
///
/// A reducer may keep state between calls (a warm-started sort): use one per consequent
/// vector. reduce() never allocates and never throws.
class TypeReducer {
 public:
  virtual ~TypeReducer() = default;
  /// theta[0..f.size) are the consequents (θ_L for Bound::left, θ_R for Bound::right);
  /// writes xi[0..f.size).
  virtual double reduce(Bound bound, const RuleVector& theta, const FiringIntervals& f, RuleVector& xi) = 0;
};

/// The reducer controller.type_reduction names: `fast` (FixedPointReducer, which falls back on
/// the exact ScanReducer at ties) or `km` (KarnikMendelReducer, the paper's iteration).
std::unique_ptr<TypeReducer> make_type_reducer(TypeReduction method);

}  // namespace octosim::control
