#pragma once
/// Fixed-size containers shared by the fuzzy systems and their type reducers
/// (docs/model.md §5). Everything has room for the controller's 7×7 grid, so a control
/// step never allocates; a system with fewer rules uses the first `size` entries.

#include <array>
#include <cstddef>

namespace octosim::control {

inline constexpr std::size_t kMaxRules = 49;

/// One value per rule, in rule order (consequents θ, basis vectors ξ).
using RuleVector = std::array<double, kMaxRules>;

/// Firing intervals [f̲^l, f̄^l] of `size` rules, (23), known only up to a common positive factor
/// (which changes neither y nor ξ). Invariant: 0 ≤ lower[l] ≤ upper[l].
struct FiringIntervals {
  RuleVector lower{};
  RuleVector upper{};
  std::size_t size = 0;
  /// Known to have lower[l] == upper[l] for every rule (a type-1 system): every partition of
  /// the rules then gives the same y, so a reducer may skip finding the switch point.
  bool crisp = false;
};

/// Which end of the type-reduced interval [y_L, y_R] of (24)-(27) is wanted.
enum class Bound { left, right };

}  // namespace octosim::control
