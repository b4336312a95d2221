#pragma once
/// The branch-free passes over a subsystem's rules that the fast type reduction and the adaptive
/// laws are made of (docs/model.md §5, §7). Each pass reads the rules once, four at a time
/// (simd.hpp), and gives the same bits on either width (tested): a run's numbers do not depend
/// on the machine it ran on.

#include <cstddef>

#include "control/fuzzy/simd.hpp"

namespace octosim::control::rule_passes {

/// One consequent vector read under one partition of the rules: a rule with θ^l < y takes its
/// `below` firing, the others their `above` firing (left end: below = f̄, above = f̲; right end:
/// the reverse, (24)-(27)).
struct PartitionSlot {
  const double* theta;
  const double* below;
  const double* above;
  double y;
  double* weights;  ///< out: the chosen firing w^l of every rule
};

/// What one pass learns about a slot's partition.
struct PartitionSums {
  double num;  ///< Σ w^l θ^l
  double den;  ///< Σ w^l
  /// Largest θ^l < y (−∞ if none) and smallest θ^l ≥ y (+∞ if none). Rules whose side does not
  /// matter (below = above) count too: a bracket they narrow is only more cautious, and testing
  /// for them would cost the pass a quarter of its time.
  double below_max;
  double above_min;
};

/// A pass over rules [0, m) for each of `count` slots (a subsystem's four reductions in one
/// call). Sums add only non-negative weights (a rule can outweigh another by 1e200; a
/// difference would cancel it).
void partition(const PartitionSlot* slots, int count, std::size_t m, PartitionSums* out);

/// Σ w θ and Σ w of a slot's partition with every rule within `tie` of `at` (|θ − at| ≤ tie) put
/// on its other side: how much the rules whose side rounding cannot decide could move y. Does
/// not write the weights.
struct FlippedSums {
  double num;
  double den;
};
FlippedSums flipped_partition(const PartitionSlot& slot, double at, double tie, std::size_t m);

/// One adaptive law's Euler step, (32)-(35), and its projection onto the box [low, high]:
/// θ^l ← min(max(θ^l + rate · w^l, low), high).
struct LawSlot {
  double* theta;
  const double* weights;
  double rate;
  double low;
  double high;
};

/// The steps of `count` laws over rules [0, m).
void step_and_project(const LawSlot* laws, int count, std::size_t m);

/// Each law's step, then the partition of the stepped θ, in one pass: the adaptive laws of one
/// control step and the type reductions of the next read the rules once. laws[k].theta must be
/// slots[k].theta and laws[k].weights slots[k].weights (the previous weights, which the pass
/// then overwrites with the new ones).
void step_then_partition(const LawSlot* laws, const PartitionSlot* slots, int count, std::size_t m,
                         PartitionSums* out);

/// out[7 i + j] = a[i] · b[j] over the 7 × 7 grid, (23): the firing of every rule from the two
/// inputs' seven factors.
void grid_product(const double* a, const double* b, double* out);

/// The same with a chosen implementation (`best`: AVX2 where the CPU has it; tests run both).
using Width = simd::Width;
void partition(Width width, const PartitionSlot* slots, int count, std::size_t m, PartitionSums* out);
FlippedSums flipped_partition(Width width, const PartitionSlot& slot, double at, double tie, std::size_t m);
void step_and_project(Width width, const LawSlot* laws, int count, std::size_t m);
void grid_product(Width width, const double* a, const double* b, double* out);
void step_then_partition(Width width, const LawSlot* laws, const PartitionSlot* slots, int count,
                         std::size_t m, PartitionSums* out);

}  // namespace octosim::control::rule_passes
