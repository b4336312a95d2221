#include "control/fuzzy/fixed_point_reducer.hpp"

#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace octosim::control {

namespace {

constexpr int kMaxIterations = 64;  // KM needs at most M + 1 partitions; more means a rounding cycle
constexpr double kTieTolerance = 1e-12;

struct Sums {
  double num, den;
};

// Σ w_l θ_l and Σ w_l with w_l = below_l if (θ_l < y) != flip_l else above_l, where flip_l holds
// for rules within `tie` of `at` (tie < 0: none). Only non-negative weights are ever added (no
// "all above, minus those below" shortcut): a rule can outweigh another by 1e200, and a
// difference would cancel the small one away. Two lanes, summed at the end: the compiler may not
// reorder a floating-point sum by itself.
Sums partition_sums(const RuleVector& theta, const RuleVector& below, const RuleVector& above, std::size_t m,
                    double y, double at = 0.0, double tie = -1.0) {
  std::size_t l = 0;
  double num = 0.0, den = 0.0;
#if defined(__SSE2__)
  const __m128d vy = _mm_set1_pd(y), vat = _mm_set1_pd(at), vtie = _mm_set1_pd(tie);
  const __m128d abs_mask = _mm_castsi128_pd(_mm_set1_epi64x(0x7fffffffffffffffLL));
  __m128d vn = _mm_setzero_pd(), vd = _mm_setzero_pd();
  for (; l + 2 <= m; l += 2) {
    const __m128d th = _mm_loadu_pd(&theta[l]);
    const __m128d flip = _mm_cmple_pd(_mm_and_pd(_mm_sub_pd(th, vat), abs_mask), vtie);
    const __m128d take_below = _mm_xor_pd(_mm_cmplt_pd(th, vy), flip);
    const __m128d w = _mm_or_pd(_mm_and_pd(take_below, _mm_loadu_pd(&below[l])),
                                _mm_andnot_pd(take_below, _mm_loadu_pd(&above[l])));
    vn = _mm_add_pd(vn, _mm_mul_pd(w, th));
    vd = _mm_add_pd(vd, w);
  }
  alignas(16) double n2[2], d2[2];
  _mm_store_pd(n2, vn);
  _mm_store_pd(d2, vd);
  num = n2[0] + n2[1];
  den = d2[0] + d2[1];
#endif
  for (; l < m; ++l) {
    const bool flip = std::abs(theta[l] - at) <= tie;
    const double w = ((theta[l] < y) != flip) ? below[l] : above[l];
    num += w * theta[l];
    den += w;
  }
  return {num, den};
}

struct Check {
  bool moved;  // a rule whose side matters has θ in [lo, hi)
  bool tied;   // a rule whose side matters has |θ − at| <= tie
};

Check check_partition(const RuleVector& theta, const RuleVector& below, const RuleVector& above,
                      std::size_t m, double lo, double hi, double at, double tie) {
  std::size_t l = 0;
  int moved = 0, tied = 0;
#if defined(__SSE2__)
  const __m128d vlo = _mm_set1_pd(lo), vhi = _mm_set1_pd(hi), vat = _mm_set1_pd(at), vtie = _mm_set1_pd(tie);
  const __m128d abs_mask = _mm_castsi128_pd(_mm_set1_epi64x(0x7fffffffffffffffLL));
  for (; l + 2 <= m; l += 2) {
    const __m128d th = _mm_loadu_pd(&theta[l]);
    const __m128d matters = _mm_cmpneq_pd(_mm_loadu_pd(&below[l]), _mm_loadu_pd(&above[l]));
    const __m128d in = _mm_and_pd(_mm_cmpge_pd(th, vlo), _mm_cmplt_pd(th, vhi));
    const __m128d near = _mm_cmple_pd(_mm_and_pd(_mm_sub_pd(th, vat), abs_mask), vtie);
    moved |= _mm_movemask_pd(_mm_and_pd(in, matters));
    tied |= _mm_movemask_pd(_mm_and_pd(near, matters));
  }
#endif
  for (; l < m; ++l) {
    const bool matters = below[l] != above[l];
    moved |= (theta[l] >= lo) & (theta[l] < hi) & matters;
    tied |= (std::abs(theta[l] - at) <= tie) & matters;
  }
  return {moved != 0, tied != 0};
}

// ξ_l = w_l / Σ w, in rule order.
void write_basis(const RuleVector& theta, const RuleVector& below, const RuleVector& above, std::size_t m,
                 double y, double inv, RuleVector& xi) {
  std::size_t l = 0;
#if defined(__SSE2__)
  const __m128d vy = _mm_set1_pd(y), vinv = _mm_set1_pd(inv);
  for (; l + 2 <= m; l += 2) {
    const __m128d take_below = _mm_cmplt_pd(_mm_loadu_pd(&theta[l]), vy);
    const __m128d w = _mm_or_pd(_mm_and_pd(take_below, _mm_loadu_pd(&below[l])),
                                _mm_andnot_pd(take_below, _mm_loadu_pd(&above[l])));
    _mm_storeu_pd(&xi[l], _mm_mul_pd(w, vinv));
  }
#endif
  for (; l < m; ++l) xi[l] = (theta[l] < y ? below[l] : above[l]) * inv;
}

}  // namespace

double FixedPointReducer::reduce(Bound bound, const RuleVector& theta, const FiringIntervals& f,
                                 RuleVector& xi) {
  const std::size_t m = f.size;
  const bool left = bound == Bound::left;
  // Rules below y take `below`'s firing, the others `above`'s.
  const RuleVector& below = left ? f.upper : f.lower;
  const RuleVector& above = left ? f.lower : f.upper;

  double y = previous_;
  if (!warm_) {  // KM's start: the centre of the firing intervals
    double n = 0.0, d = 0.0;
    for (std::size_t l = 0; l < m; ++l) {
      const double w = 0.5 * (below[l] + above[l]);
      n += w * theta[l];
      d += w;
    }
    if (!(d > 0.0)) return fallback_.reduce(bound, theta, f, xi);
    y = n / d;
  }

  for (int iter = 0; iter < kMaxIterations; ++iter) {
    const Sums s = partition_sums(theta, below, above, m, y);
    if (!(s.den > 0.0)) break;
    const double next = s.num / s.den;
    // Converged when no θ (of a rule whose side matters) lies between y and next: both induce
    // the same partition, so next = F(next). A step within rounding of y is settled too (near-
    // equal θ would otherwise cycle on rounding); the tie check then decides if that is safe.
    const double tie = kTieTolerance * (1.0 + std::abs(next));
    const double lo = std::min(y, next), hi = std::max(y, next);
    const Check c = check_partition(theta, below, above, m, lo, hi, next, tie);
    if (c.moved && hi - lo > tie) {
      y = next;
      continue;
    }
    // A rule whose θ rounds to next sits on an undecidable side. When it outweighs the rest by
    // many orders its side decides y (rounding hides the others' tiny pull), so if moving the
    // tied rules across changes y, the exact scan settles it.
    if (c.tied) {
      const Sums alt = partition_sums(theta, below, above, m, y, next, tie);
      if (!(alt.den > 0.0 && std::abs(alt.num / alt.den - next) <= 1e-2 * tie)) break;
    }
    write_basis(theta, below, above, m, y, 1.0 / s.den, xi);
    previous_ = next;
    warm_ = std::isfinite(next);
    return next;
  }
  const double exact = fallback_.reduce(bound, theta, f, xi);
  previous_ = exact;
  warm_ = std::isfinite(exact);
  return exact;
}

}  // namespace octosim::control
