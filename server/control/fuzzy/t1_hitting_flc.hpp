#pragma once
/// Type-1 fuzzy hitting control, (8)-(13) (docs/model.md §6).

#include <array>

#include "control/fuzzy/triangular_mf.hpp"

namespace octosim::control {

/// Input s, three triangular sets N, Z, P peaking at −β, 0, +β (N a left shoulder, P a right
/// one); rules "s is N → −1", "s is Z → 0", "s is P → +1"; weighted-average defuzzification:
///   T1FLC(s) = (−α_N + 0·α_Z + α_P) / (α_N + α_Z + α_P).
/// The sets form a partition of unity, so this equals sat(s/β): a boundary layer of width β
/// that removes the chattering of sign(s).
class T1HittingFlc {
 public:
  /// @throws std::invalid_argument unless β > 0 and finite.
  explicit T1HittingFlc(double beta);

  double output(double s) const;

 private:
  std::array<TriangularMf, 3> sets_;  // N, Z, P
  static constexpr std::array<double, 3> kSingletons = {-1.0, 0.0, 1.0};
};

}  // namespace octosim::control
