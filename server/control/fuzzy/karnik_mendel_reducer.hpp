#pragma once
/// The paper's type reduction: the Karnik-Mendel iteration (Section 3, steps 1-4) for the switch
/// points of (24)-(27) (controller.type_reduction = "km").

#include "control/fuzzy/sorted_order.hpp"
#include "control/fuzzy/type_reducer.hpp"

namespace octosim::control {

/// For the left end, with θ sorted ascending:
///  1. start from the mid-point firings w^l = ½(f̲^l + f̄^l), y = Σ w θ / Σ w;
///  2. find the switch point k: the number of θ^l < y (decided by the sign of Σ w (θ − θ^l),
///     which stays exact when one rule outweighs the others by many orders of magnitude);
///  3. y' = the mean with f̄ for the first k rules and f̲ for the others, (25);
///  4. stop when k no longer changes, else y = y' and go to 2.
/// The right end runs the same steps on −θ (y_R(θ) = −y_L(−θ)). KM converges monotonically in
/// at most M iterations [Mendel & Liu, IEEE Trans. Fuzzy Syst. 15(2), 2007]; the loop is
/// capped at M + 2 all the same. The sort reuses the previous order (SortedOrder).
class KarnikMendelReducer final : public TypeReducer {
 public:
  double reduce(Bound bound, const RuleVector& theta, const FiringIntervals& f, RuleVector& xi) override;

 private:
  SortedOrder order_;
};

}  // namespace octosim::control
