#include "control/fuzzy/brute_force_reducer.hpp"

#include <algorithm>
#include <array>
#include <cstdint>

namespace octosim::control {

double BruteForceReducer::reduce(Bound bound, const RuleVector& theta, const FiringIntervals& f,
                                 RuleVector& xi) {
  const std::size_t m = f.size;
  std::array<std::uint8_t, kMaxRules> order;
  for (std::size_t i = 0; i < m; ++i) order[i] = static_cast<std::uint8_t>(i);
  std::sort(
      order.begin(), order.begin() + static_cast<std::ptrdiff_t>(m),
      [&](std::uint8_t a, std::uint8_t b) { return theta[a] < theta[b] || (theta[a] == theta[b] && a < b); });

  // Left end: the first k sorted rules take f̄, the others f̲, (25). Right end: the reverse, (27).
  const RuleVector& head = bound == Bound::left ? f.upper : f.lower;
  const RuleVector& tail = bound == Bound::left ? f.lower : f.upper;
  bool found = false;
  double best_y = 0.0;
  std::size_t best_k = 0;
  for (std::size_t k = 0; k <= m; ++k) {
    double num = 0.0, den = 0.0;
    for (std::size_t i = 0; i < m; ++i) {
      const double w = i < k ? head[order[i]] : tail[order[i]];
      num += w * theta[order[i]];
      den += w;
    }
    if (den == 0.0) continue;  // no rule carries weight at this switch point
    const double y = num / den;
    if (!found || (bound == Bound::left ? y < best_y : y > best_y)) {
      found = true;
      best_y = y;
      best_k = k;
    }
  }
  if (!found) {
    std::fill(xi.begin(), xi.begin() + static_cast<std::ptrdiff_t>(m), 0.0);
    return 0.0;
  }
  double den = 0.0;
  for (std::size_t i = 0; i < m; ++i) den += i < best_k ? head[order[i]] : tail[order[i]];
  for (std::size_t i = 0; i < m; ++i) xi[order[i]] = (i < best_k ? head[order[i]] : tail[order[i]]) / den;
  return best_y;
}

}  // namespace octosim::control
