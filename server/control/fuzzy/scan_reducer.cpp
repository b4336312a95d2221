#include "control/fuzzy/scan_reducer.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <limits>

namespace octosim::control {

namespace {
static_assert(kMaxRules + 1 <= 64, "switch points are kept as bits of a 64-bit word");
}  // namespace

double ScanReducer::reduce(Bound bound, const RuleVector& theta, const FiringIntervals& f, RuleVector& xi) {
  const std::size_t m = f.size;
  order_.update(theta, m);

  // Rules in scan order: ascending θ for the left end; for the right end descending, θ negated.
  const bool left = bound == Bound::left;
  const double sign = left ? 1.0 : -1.0;
  std::array<std::uint8_t, kMaxRules> rule;
  alignas(32) std::array<double, kMaxRules> th, lo, delta;
  for (std::size_t i = 0; i < m; ++i) {
    const std::size_t pos = left ? i : m - 1 - i;
    const std::size_t r = order_.at(pos);
    rule[i] = static_cast<std::uint8_t>(r);
    th[i] = sign * order_.key_at(pos);
    lo[i] = f.lower[r];
    delta[i] = f.upper[r] - f.lower[r];
  }

  // num[k], den[k]: the sums of (25) at switch point k. k = 0 has every rule at f̲; k → k + 1
  // raises rule k by Δ. The prefix sums run as two independent halves (added up afterwards) so
  // that the two dependency chains of adds overlap.
  double base_num = 0.0, base_den = 0.0;
  for (std::size_t i = 0; i < m; ++i) {
    base_num += lo[i] * th[i];
    base_den += lo[i];
  }
  alignas(32) std::array<double, kMaxRules + 1> num, den;
  const std::size_t half = m / 2;
  double na = 0.0, da = 0.0, nb = 0.0, db = 0.0;
  for (std::size_t i = 0; i < half; ++i) {
    na += delta[i] * th[i];
    da += delta[i];
    num[i + 1] = na;
    den[i + 1] = da;
    nb += delta[half + i] * th[half + i];
    db += delta[half + i];
    num[half + i + 1] = nb;
    den[half + i + 1] = db;
  }
  if (m % 2 == 1) {
    nb += delta[m - 1] * th[m - 1];
    db += delta[m - 1];
    num[m] = nb;
    den[m] = db;
  }
  num[0] = base_num;
  den[0] = base_den;
  for (std::size_t k = 1; k <= half; ++k) {
    num[k] += base_num;
    den[k] += base_den;
  }
  for (std::size_t k = half + 1; k <= m; ++k) {
    num[k] += base_num + na;
    den[k] += base_den + da;
  }

  // y(k + 1) < y(k) exactly when θ_k < y(k), i.e. θ_k den[k] < num[k] (or den[k] = 0: y(k)
  // does not exist yet). y(k) falls while this holds and rises after, so the minimum is where it
  // stops holding. Rounding can flip the test only where θ_k ≈ y(k), i.e. where the step is
  // rounding-sized, so every such local minimum is evaluated, not just the first: the smallest
  // is within rounding of the true minimum, however the weights are spread (one rule may
  // outweigh the others by 1e200). One division per local minimum, usually one.
  std::uint64_t falls = 0;
  for (std::size_t k = 0; k < m; ++k) {
    falls |= static_cast<std::uint64_t>(den[k] == 0.0 || th[k] * den[k] < num[k]) << k;
  }
  const std::uint64_t all = (std::uint64_t{2} << m) - 1;  // switch points 0..m
  std::uint64_t minima = ~falls & ((falls << 1) | 1) & all;
  std::size_t best = m + 1;
  double best_y = std::numeric_limits<double>::infinity();
  while (minima != 0) {
    const auto k = static_cast<std::size_t>(std::countr_zero(minima));
    minima &= minima - 1;
    if (!(den[k] > 0.0)) continue;  // a zero denominator is skipped
    const double y = num[k] / den[k];
    if (best > m || y < best_y) {
      best = k;
      best_y = y;
    }
  }
  if (best > m) {  // no rule fires
    std::fill(xi.begin(), xi.begin() + static_cast<std::ptrdiff_t>(m), 0.0);
    return 0.0;
  }
  if (den[best] >= std::numeric_limits<double>::min()) {
    const double inv = 1.0 / den[best];
    for (std::size_t i = 0; i < m; ++i) xi[rule[i]] = (i < best ? lo[i] + delta[i] : lo[i]) * inv;
  } else {  // a subnormal sum (not from It2TskFls): 1/den would overflow
    for (std::size_t i = 0; i < m; ++i) xi[rule[i]] = (i < best ? lo[i] + delta[i] : lo[i]) / den[best];
  }
  return sign * best_y;
}

}  // namespace octosim::control
