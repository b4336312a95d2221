#pragma once
/// Reference type reduction: (24)-(27) evaluated literally at every switch point.

#include "control/fuzzy/type_reducer.hpp"

namespace octosim::control {

/// Sorts θ afresh, then evaluates the sums of (24)-(27) from scratch for each of the M + 1 switch
/// points: O(M²), no shared sums, no iteration. It is the yardstick the other reducers are
/// tested and benchmarked against, not meant for the control loop.
class BruteForceReducer final : public TypeReducer {
 public:
  double reduce(Bound bound, const RuleVector& theta, const FiringIntervals& f, RuleVector& xi) override;
};

}  // namespace octosim::control
