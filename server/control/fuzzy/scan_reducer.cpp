#include "control/fuzzy/scan_reducer.hpp"

#include <algorithm>
#include <array>
#include <limits>

namespace octosim::control {

double ScanReducer::reduce(Bound bound, const RuleVector& theta, const FiringIntervals& f, RuleVector& xi) {
  const std::size_t m = f.size;
  order_.update(theta, m);

  // Rules in scan order: ascending θ for the left end, descending (and θ negated) for the right.
  const bool left = bound == Bound::left;
  const double sign = left ? 1.0 : -1.0;
  std::array<std::uint8_t, kMaxRules> rule;
  alignas(32) std::array<double, kMaxRules> th, lo, delta;
  for (std::size_t i = 0; i < m; ++i) {
    const std::size_t r = order_.at(left ? i : m - 1 - i);
    rule[i] = static_cast<std::uint8_t>(r);
    th[i] = sign * theta[r];
    lo[i] = f.lower[r];
    delta[i] = f.upper[r] - f.lower[r];
  }

  // k = 0: every rule at its lower firing.
  alignas(32) std::array<double, kMaxRules + 1> num, den;
  double n0 = 0.0, d0 = 0.0;
  for (std::size_t i = 0; i < m; ++i) {
    n0 += lo[i] * th[i];
    d0 += lo[i];
  }
  num[0] = n0;
  den[0] = d0;
  // k → k + 1 raises rule k from f̲ to f̄, (25).
  for (std::size_t k = 0; k < m; ++k) {
    num[k + 1] = num[k] + delta[k] * th[k];
    den[k + 1] = den[k] + delta[k];
  }
  alignas(32) std::array<double, kMaxRules + 1> y;
  constexpr double kSkip = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k <= m; ++k) y[k] = den[k] > 0.0 ? num[k] / den[k] : kSkip;

  std::size_t best = 0;
  for (std::size_t k = 1; k <= m; ++k) {
    if (y[k] < y[best]) best = k;
  }
  if (!(den[best] > 0.0)) {  // no rule fires
    std::fill(xi.begin(), xi.begin() + static_cast<std::ptrdiff_t>(m), 0.0);
    return 0.0;
  }
  if (den[best] >= std::numeric_limits<double>::min()) {
    const double inv = 1.0 / den[best];
    for (std::size_t i = 0; i < m; ++i) xi[rule[i]] = (i < best ? lo[i] + delta[i] : lo[i]) * inv;
  } else {  // a subnormal sum (not from It2TskFls): 1/den would overflow
    for (std::size_t i = 0; i < m; ++i) xi[rule[i]] = (i < best ? lo[i] + delta[i] : lo[i]) / den[best];
  }
  return sign * y[best];
}

}  // namespace octosim::control
