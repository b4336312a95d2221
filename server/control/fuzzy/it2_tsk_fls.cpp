#include "control/fuzzy/it2_tsk_fls.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace octosim::control {

namespace {

using Sets = std::array<GaussianIt2Mf, It2TskFls::kSetsPerInput>;

Sets make_sets(double range, const Footprint& footprint) {
  if (!(range > 0.0) || !std::isfinite(range)) {
    throw std::invalid_argument("It2TskFls: every input range must be positive and finite");
  }
  constexpr double kIntervals = It2TskFls::kSetsPerInput - 1;
  const double spacing = 2.0 * range / kIntervals;
  return [&]<std::size_t... I>(std::index_sequence<I...>) {
    return Sets{GaussianIt2Mf(-range + spacing * static_cast<double>(I), spacing, footprint)...};
  }
  (std::make_index_sequence<It2TskFls::kSetsPerInput>{});
}

/// exp(log μ − max_i log μ̄_i) for one input: each factor of (23) scaled by the input's largest
/// upper membership.
struct InputFactors {
  std::array<double, It2TskFls::kSetsPerInput> lower, upper;
};

/// A factor below e^−345 ≈ 1e-150 of the input's strongest set is set to 0, so that a rule's
/// firing, the product of two factors, is either 0 or a normal double (≥ 1e-300): subnormal
/// weights would lose relative precision in the type reduction, and a rule 1e-150 times weaker
/// than the strongest contributes nothing anyway.
constexpr double kLogFactorFloor = -345.0;

double factor(double log_mu, double largest) {
  const double e = log_mu - largest;
  return e < kLogFactorFloor ? 0.0 : std::exp(e);
}

InputFactors input_factors(const Sets& sets, double x) {
  std::array<LogMembership, It2TskFls::kSetsPerInput> log_mu;
  double largest = -INFINITY;
  for (std::size_t i = 0; i < sets.size(); ++i) {
    log_mu[i] = sets[i].log_membership(x);
    largest = std::max(largest, log_mu[i].upper);
  }
  InputFactors f;
  for (std::size_t i = 0; i < sets.size(); ++i) {
    f.upper[i] = factor(log_mu[i].upper, largest);
    // `scaled` and type-1 share the exponent: one exp() instead of two.
    const double lower_shape =
        log_mu[i].lower == log_mu[i].upper ? f.upper[i] : factor(log_mu[i].lower, largest);
    f.lower[i] = log_mu[i].lower_height * lower_shape;
  }
  return f;
}

}  // namespace

It2TskFls::It2TskFls(const std::array<double, kInputs>& range, const Footprint& footprint)
    : sets_{make_sets(range[0], footprint), make_sets(range[1], footprint)} {}

void It2TskFls::fire(double x1, double x2, FiringIntervals& out) const {
  // The product t-norm turns a rule's firing into a sum of exponents, log μ_i(x1) + log μ_j(x2),
  // and the largest sum over the grid is the sum of the two inputs' largest exponents. So
  // subtracting each input's own maximum before exponentiating is the same as subtracting the
  // rule maximum, at 2 × 7 exponentials instead of 49.
  const InputFactors a = input_factors(sets_[0], x1);
  const InputFactors b = input_factors(sets_[1], x2);
  for (std::size_t i = 0; i < kSetsPerInput; ++i) {
    for (std::size_t j = 0; j < kSetsPerInput; ++j) {
      out.upper[i * kSetsPerInput + j] = a.upper[i] * b.upper[j];  // (23)
      out.lower[i * kSetsPerInput + j] = a.lower[i] * b.lower[j];
    }
  }
  out.size = kRules;
}

}  // namespace octosim::control
