#include "control/fuzzy/scan_reducer.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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
  // (16-bit indices: stores through a char type could alias the doubles and block vectorising.)
  std::array<std::uint16_t, kMaxRules> rule;
  alignas(32) std::array<double, kMaxRules + 1> th;  // th[m] = 0: read, never used, by the sweep
  alignas(32) std::array<double, kMaxRules> lo, delta;
  for (std::size_t i = 0; i < m; ++i) {
    const std::size_t pos = left ? i : m - 1 - i;
    const std::size_t r = order_.at(pos);
    rule[i] = static_cast<std::uint16_t>(r);
    th[i] = sign * order_.key_at(pos);
    lo[i] = f.lower[r];
    delta[i] = f.upper[r] - f.lower[r];
  }
  th[m] = 0.0;

  // num[k], den[k]: the sums of (25) at switch point k. k = 0 has every rule at f̲; k → k + 1
  // raises rule k by Δ. Sums run as independent chains (four for the base, two halves for the
  // prefix, whose offsets are added in the next pass) so that their adds overlap.
  double bn[4] = {0, 0, 0, 0}, bd[4] = {0, 0, 0, 0};
  std::size_t i = 0;
  for (; i + 4 <= m; i += 4) {
    for (std::size_t j = 0; j < 4; ++j) {
      bn[j] += lo[i + j] * th[i + j];
      bd[j] += lo[i + j];
    }
  }
  for (; i < m; ++i) {
    bn[0] += lo[i] * th[i];
    bd[0] += lo[i];
  }
  const double base_num = (bn[0] + bn[1]) + (bn[2] + bn[3]);
  const double base_den = (bd[0] + bd[1]) + (bd[2] + bd[3]);

  alignas(32) std::array<double, kMaxRules + 1> rel_num, rel_den;  // prefix sums within a half
  const std::size_t half = m / 2;
  double na = 0.0, da = 0.0, nb = 0.0, db = 0.0;
  rel_num[0] = rel_den[0] = 0.0;
  for (std::size_t k = 0; k < half; ++k) {
    na += delta[k] * th[k];
    da += delta[k];
    rel_num[k + 1] = na;
    rel_den[k + 1] = da;
    nb += delta[half + k] * th[half + k];
    db += delta[half + k];
    rel_num[half + k + 1] = nb;
    rel_den[half + k + 1] = db;
  }
  if (m % 2 == 1) {
    nb += delta[m - 1] * th[m - 1];
    db += delta[m - 1];
    rel_num[m] = nb;
    rel_den[m] = db;
  }

  // y(k + 1) < y(k) exactly when θ_k < y(k), i.e. θ_k den[k] < num[k] (or den[k] = 0: y(k)
  // does not exist yet). y(k) falls while this holds and rises after, so the minimum is where it
  // stops holding. Rounding can flip the test only where θ_k ≈ y(k), i.e. where the step is
  // rounding-sized, so every such local minimum is evaluated, not just the first: the smallest
  // is within rounding of the true minimum, however the weights are spread (one rule may
  // outweigh the others by 1e200). One division per local minimum, usually one.
  alignas(32) std::array<double, kMaxRules + 1> num, den;
  std::uint64_t falls = 0;  // bit k: y(k + 1) < y(k)
  auto sweep = [&](std::size_t from, std::size_t to, double off_num, double off_den) {
    std::size_t k = from;
#if defined(__SSE2__)
    const __m128d on = _mm_set1_pd(off_num), od = _mm_set1_pd(off_den), zero = _mm_setzero_pd();
    for (; k + 2 <= to; k += 2) {
      const __m128d n = _mm_add_pd(on, _mm_loadu_pd(&rel_num[k]));
      const __m128d d = _mm_add_pd(od, _mm_loadu_pd(&rel_den[k]));
      _mm_storeu_pd(&num[k], n);
      _mm_storeu_pd(&den[k], d);
      const __m128d f =
          _mm_or_pd(_mm_cmpeq_pd(d, zero), _mm_cmplt_pd(_mm_mul_pd(_mm_loadu_pd(&th[k]), d), n));
      falls |= static_cast<std::uint64_t>(_mm_movemask_pd(f)) << k;
    }
#endif
    for (; k < to; ++k) {
      num[k] = off_num + rel_num[k];
      den[k] = off_den + rel_den[k];
      falls |= static_cast<std::uint64_t>((den[k] == 0.0) | (th[k] * den[k] < num[k])) << k;
    }
  };
  sweep(0, half + 1, base_num, base_den);
  sweep(half + 1, m + 1, base_num + na, base_den + da);
  falls &= ~(std::uint64_t{1} << m);  // k = m is the last switch point: nothing left to raise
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
