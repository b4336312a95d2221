#pragma once
/// A sorting permutation of the consequents, kept from one control step to the next.

#include <array>
#include <cstddef>
#include <cstdint>

#include "control/fuzzy/fuzzy_types.hpp"

namespace octosim::control {

/// The adaptive laws (32)-(35) move θ by dt·γ·s·ξ a step, so the order of the consequents
/// changes little between steps. Insertion sort of the previous permutation is then about M
/// comparisons, against M log M for a fresh sort, and needs no memory beyond the permutation.
/// The order is stable: equal keys keep their previous relative order.
class SortedOrder {
 public:
  /// Re-sorts the permutation so that key[at(0)] ≤ key[at(1)] ≤ … ≤ key[at(size−1)]. A change
  /// of size restarts from the identity. NaN keys leave the order unspecified (but valid).
  void update(const RuleVector& key, std::size_t size);

  /// The index of the i-th smallest key.
  std::size_t at(std::size_t i) const { return perm_[i]; }
  /// The i-th smallest key itself, key[at(i)], as of the last update (kept contiguous so the
  /// sort and its users scan memory in order).
  double key_at(std::size_t i) const { return sorted_[i]; }
  std::size_t size() const { return size_; }

 private:
  std::array<std::uint16_t, kMaxRules> perm_{};  // not a char type: no aliasing with sorted_
  RuleVector sorted_{};
  std::size_t size_ = 0;
};

}  // namespace octosim::control
