#include "control/fuzzy/it2_tsk_fls.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <utility>

#include "control/fuzzy/rule_passes.hpp"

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

using Row = It2TskFls::GaussianRow;
constexpr std::size_t kSets = It2TskFls::kSetsPerInput;

// Bounds that keep every number of the recurrence a normal double: a ratio A·B^(2j−1) is at
// least e^−(300 + 11·20) = e^−520, and a factor it multiplies is ≥ e^−345 or about to be cut.
constexpr double kMaxRowExponent = 20.0;     // |k| spacing², per footprint
constexpr double kMaxInputExponent = 300.0;  // |2 k spacing d|, per input

Row make_row(const Sets& sets) {
  Row r;
  const std::optional<GaussianExponents> e = sets[0].gaussian_exponents();
  if (!e) return r;
  r.exponents = *e;
  r.spacing = sets[1].centre() - sets[0].centre();
  for (std::size_t i = 0; i < kSets; ++i) {
    r.centre[i] = sets[i].centre();
    const std::optional<GaussianExponents> ei = sets[i].gaussian_exponents();
    if (!ei || ei->k_upper != e->k_upper || ei->k_lower != e->k_lower) return r;
    // The recurrence steps by one spacing: the grid must be even to rounding.
    if (i > 0 && std::fabs((r.centre[i] - r.centre[i - 1]) - r.spacing) > 1e-12 * r.spacing) return r;
  }
  r.b_upper = e->k_upper * r.spacing * r.spacing;
  r.b_lower = e->k_lower * r.spacing * r.spacing;
  if (!(std::fabs(r.b_upper) <= kMaxRowExponent && std::fabs(r.b_lower) <= kMaxRowExponent)) return r;
  for (std::size_t n = 0; n + 1 < kSets; ++n) {
    r.odd_upper[n] = std::exp(static_cast<double>(2 * n + 1) * r.b_upper);
    r.odd_lower[n] = std::exp(static_cast<double>(2 * n + 1) * r.b_lower);
  }
  r.usable = true;
  return r;
}

/// factor_i = exp(log μ_i − log μ̄_p) with p the nearest centre (the largest μ̄) and j = i − p:
///   log μ_i − log μ̄_p = e_p + j² b + j a,   a = −2 k spacing (x − c_p),  b = k spacing²,
/// so consecutive factors away from p differ by the ratio A B^(2j−1) (up) or B^(2j−1) / A (down),
/// A = e^a: one exp() and one division per exponent, the powers of B being constants. Writes one
/// side (upper, or lower for a footprint whose lower MF has its own width) into out.
void gaussian_side(const Row& r, std::size_t p, double d, double k, double b, double e_p,
                   const std::array<double, kSets - 1>& odd, double height, std::array<double, kSets>& out) {
  const double a = -2.0 * k * r.spacing * d;
  const double A = std::exp(a), inv_A = 1.0 / A;
  const double at_p = e_p < kLogFactorFloor ? 0.0 : (e_p == 0.0 ? 1.0 : std::exp(e_p));
  out[p] = height * at_p;
  // Inside the grid no exponent comes near the cut (b < 0, |j| <= 6): the usual case, unchecked.
  constexpr double kFar = static_cast<double>(kSets - 1);
  const bool checked = e_p + kFar * kFar * b - kFar * std::fabs(a) < kLogFactorFloor;
  double v = at_p;
  for (std::size_t j = 1; p + j < kSets; ++j) {
    v *= A * odd[j - 1];
    const double jd = static_cast<double>(j);
    out[p + j] = checked && e_p + jd * jd * b + jd * a < kLogFactorFloor ? 0.0 : height * v;
  }
  v = at_p;
  for (std::size_t j = 1; j <= p; ++j) {
    v *= inv_A * odd[j - 1];
    const double jd = static_cast<double>(j);
    out[p - j] = checked && e_p + jd * jd * b - jd * a < kLogFactorFloor ? 0.0 : height * v;
  }
}

bool recurrence_factors(const Row& r, double x, InputFactors& f) {
  const double position = (x - r.centre[0]) / r.spacing;
  if (!(std::fabs(position) < 1e6)) return false;
  const auto p = static_cast<std::size_t>(  // the nearest centre
      std::clamp(std::floor(position + 0.5), 0.0, static_cast<double>(kSets - 1)));
  const double d = x - r.centre[p];
  const GaussianExponents& e = r.exponents;
  if (!(std::fabs(2.0 * e.k_upper * r.spacing * d) <= kMaxInputExponent &&
        std::fabs(2.0 * e.k_lower * r.spacing * d) <= kMaxInputExponent)) {
    return false;
  }
  gaussian_side(r, p, d, e.k_upper, r.b_upper, 0.0, r.odd_upper, 1.0, f.upper);
  if (e.shared) {
    for (std::size_t i = 0; i < kSets; ++i) f.lower[i] = e.lower_height * f.upper[i];
  } else {
    gaussian_side(r, p, d, e.k_lower, r.b_lower, (e.k_lower - e.k_upper) * d * d, r.odd_lower, e.lower_height,
                  f.lower);
  }
  return true;
}

// The product t-norm turns a rule's firing into a sum of exponents, log μ_i(x1) + log μ_j(x2),
// and the largest sum over the grid is the sum of the two inputs' largest exponents. So
// subtracting each input's own maximum before exponentiating is the same as subtracting the
// rule maximum: the grid is the outer product of the inputs' factors, (23).
void outer_product(const InputFactors& a, const InputFactors& b, FiringIntervals& out) {
  static_assert(kSets == 7);  // rule_passes::grid_product's grid
  rule_passes::grid_product(a.upper.data(), b.upper.data(), out.upper.data());  // (23)
  rule_passes::grid_product(a.lower.data(), b.lower.data(), out.lower.data());
  out.size = It2TskFls::kRules;
}

}  // namespace

It2TskFls::It2TskFls(const std::array<double, kInputs>& range, const Footprint& footprint)
    : sets_{make_sets(range[0], footprint), make_sets(range[1], footprint)},
      rows_{make_row(sets_[0]), make_row(sets_[1])},
      crisp_(footprint.type1) {}

void It2TskFls::fire(double x1, double x2, FiringIntervals& out) const {
  InputFactors a, b;
  if (!rows_[0].usable || !recurrence_factors(rows_[0], x1, a)) a = input_factors(sets_[0], x1);
  if (!rows_[1].usable || !recurrence_factors(rows_[1], x2, b)) b = input_factors(sets_[1], x2);
  outer_product(a, b, out);
  out.crisp = crisp_;
}

void It2TskFls::fire_direct(double x1, double x2, FiringIntervals& out) const {
  outer_product(input_factors(sets_[0], x1), input_factors(sets_[1], x2), out);
  out.crisp = crisp_;
}

}  // namespace octosim::control
