#pragma once
/// Antecedents of the controller's zero-order TSK IT2 FLS: two inputs, seven interval type-2
/// Gaussian sets each, a full 7×7 grid of 49 rules, product t-norm, (21)-(23).
/// The consequents and the type reduction, (24)-(28), are kept apart (TypeReducer): F̂ and ĝ
/// share these antecedents but not their consequents (docs/model.md §7).

#include <array>
#include <cstddef>

#include "control/fuzzy/fuzzy_types.hpp"
#include "control/fuzzy/gaussian_it2_mf.hpp"

namespace octosim::control {

class It2TskFls {
 public:
  static constexpr std::size_t kInputs = 2;
  static constexpr std::size_t kSetsPerInput = 7;
  static constexpr std::size_t kRules = kSetsPerInput * kSetsPerInput;
  static_assert(kRules <= kMaxRules);

  /// Input j's centres are evenly spaced over [−range[j], range[j]] and every σ equals the
  /// spacing 2r/6, so neighbouring upper MFs cross at exp(−1/8) ≈ 0.88 (§5 [choice]).
  /// @throws std::invalid_argument unless both ranges are positive and finite, or when the
  /// footprint is invalid (GaussianIt2Mf).
  It2TskFls(const std::array<double, kInputs>& range, const Footprint& footprint);

  /// Firing intervals of the 49 rules at (x1, x2); rule l = 7 i + j combines set i of input 1
  /// with set j of input 2. f̄^l = μ̄_i(x1) μ̄_j(x2), f̲^l = μ̲_i(x1) μ̲_j(x2), (23), both
  /// divided by the largest f̄ so the strongest rule fires at exactly 1 and no input, however far
  /// from every centre, makes all rules underflow (§5 "Numerics"). Each factor weaker than 1e-150
  /// of its input's strongest is cut to 0, so every firing is 0 or a normal double ≥ 1e-300.
  ///
  /// Gaussian footprints (all but uncertain_mean) are evaluated by a recurrence from the nearest
  /// centre, with two exp() per input (four for uncertain_sigma) instead of one per set; inputs
  /// far outside the grid, and uncertain_mean, take one exp() per set (fire_direct).
  void fire(double x1, double x2, FiringIntervals& out) const;

  /// The same firing with every membership from its own exp(): the reference the recurrence is
  /// tested against (agreement to ~1e-15 relative).
  void fire_direct(double x1, double x2, FiringIntervals& out) const;

  const GaussianIt2Mf& set(std::size_t input, std::size_t i) const { return sets_[input][i]; }

  /// One input's seven Gaussians as the recurrence needs them (fire).
  struct GaussianRow {
    bool usable = false;
    std::array<double, kSetsPerInput> centre{};
    double spacing = 0.0;
    GaussianExponents exponents{};
    double b_upper = 0.0, b_lower = 0.0;                             // k · spacing²
    std::array<double, kSetsPerInput - 1> odd_upper{}, odd_lower{};  // exp((2n + 1) b)
  };

 private:
  std::array<std::array<GaussianIt2Mf, kSetsPerInput>, kInputs> sets_;
  std::array<GaussianRow, kInputs> rows_;
  bool crisp_;  // a type-1 footprint: lower = upper
};

}  // namespace octosim::control
