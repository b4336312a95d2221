#include "control/fuzzy/rule_passes.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "control/fuzzy/simd.hpp"

#pragma GCC diagnostic ignored "-Wpsabi"  // the vectors never cross a call: see simd.hpp

namespace octosim::control::rule_passes {

namespace {

using simd::D2;
using simd::D4;
using simd::Int;
using simd::kGroup;
using simd::kLanes;
using simd::load;
using simd::splat;
using simd::store;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Lane j of vector h holds rule 4n + h·lanes + j on either width: lane order is the same.
template <class V, int H>
[[gnu::always_inline]] inline void lanes(const V (&v)[H], double (&out)[kGroup]) {
  for (int h = 0; h < H; ++h) std::memcpy(out + h * kLanes<V>, &v[h], sizeof(V));
}

/// (Σ w θ, Σ w) from lanes combined in one fixed order, then the rules past the last group.
template <class V, int H>
[[gnu::always_inline]] inline double total(const V (&v)[H]) {
  double x[kGroup];
  lanes(v, x);
  return (x[0] + x[1]) + (x[2] + x[3]);
}

/// θ + rate · w projected onto [low, high], (32)-(35): the same operations, in the same order, on
/// a vector and on one rule.
template <class V>
[[gnu::always_inline]] inline V stepped(const V& theta, const V& w, const V& rate, const V& low,
                                        const V& high) {
  V t = theta + rate * w;
  t = t < low ? low : t;    // std::max(t, low)
  t = high < t ? high : t;  // std::min(t, high)
  return t;
}
[[gnu::always_inline]] inline double stepped(double theta, double w, const LawSlot& law) {
  return std::min(std::max(theta + law.rate * w, law.low), law.high);
}

// One slot at a time: four slots' accumulators at once would not fit in the 16 vector registers.
// With kStep, the law's pending step is applied first (law->theta is s.theta, and its weights the
// previous weights in s.weights, read just before they are overwritten).
template <class V, bool kStep>
[[gnu::always_inline]] inline PartitionSums partition_kernel(const PartitionSlot& s, const LawSlot* law,
                                                             std::size_t m) {
  constexpr int H = kGroup / kLanes<V>;
  // Locals, so that storing the weights does not make the compiler reload the slot's pointers.
  double* __restrict stepped_theta = kStep ? law->theta : nullptr;
  const double* __restrict theta = kStep ? stepped_theta : s.theta;
  const double* __restrict below = s.below;
  const double* __restrict above = s.above;
  double* __restrict weights = s.weights;
  const V y = splat<V>(s.y), minus_inf = splat<V>(-kInf), plus_inf = splat<V>(kInf);
  const V rate = splat<V>(kStep ? law->rate : 0.0), low = splat<V>(kStep ? law->low : 0.0),
          high = splat<V>(kStep ? law->high : 0.0);
  V num[H], den[H], below_max[H], above_min[H];
  for (int h = 0; h < H; ++h) {
    num[h] = den[h] = V{};
    below_max[h] = minus_inf;
    above_min[h] = plus_inf;
  }
  std::size_t l = 0;
  for (; l + kGroup <= m; l += kGroup) {
    for (int h = 0; h < H; ++h) {
      const std::size_t i = l + static_cast<std::size_t>(h * kLanes<V>);
      V t = load<V>(theta + i);
      if constexpr (kStep) {
        t = stepped(t, load<V>(weights + i), rate, low, high);
        store(stepped_theta + i, t);
      }
      const V b = load<V>(below + i), a = load<V>(above + i);
      const auto lt = t < y;
      const V w = lt ? b : a;
      store(weights + i, w);
      num[h] += w * t;
      den[h] += w;
      // A NaN (all bits set) for rules on the other side: max and min below keep their
      // accumulator over a NaN, so the bracket needs no blend.
      const V lo_candidate = (V)((Int<V>)t | (t >= y));
      const V hi_candidate = (V)((Int<V>)t | lt);
      below_max[h] = below_max[h] < lo_candidate ? lo_candidate : below_max[h];
      above_min[h] = hi_candidate < above_min[h] ? hi_candidate : above_min[h];
    }
  }
  double lo[kGroup], hi[kGroup];
  lanes(below_max, lo);
  lanes(above_min, hi);
  PartitionSums r{total(num), total(den), std::max(std::max(lo[0], lo[1]), std::max(lo[2], lo[3])),
                  std::min(std::min(hi[0], hi[1]), std::min(hi[2], hi[3]))};
  for (; l < m; ++l) {
    double t = theta[l];
    if constexpr (kStep) t = stepped_theta[l] = stepped(t, weights[l], *law);
    const double b = below[l], a = above[l];
    const bool lt = t < s.y;
    const double w = lt ? b : a;
    weights[l] = w;
    r.num += w * t;
    r.den += w;
    // Branch-free: which side a rule falls on is data, and a mispredicted branch costs more.
    r.below_max = std::max(r.below_max, lt ? t : -kInf);
    r.above_min = std::min(r.above_min, lt ? kInf : t);
  }
  return r;
}

template <class V>
[[gnu::always_inline]] inline void partition_any(const PartitionSlot* s, const LawSlot* laws, int count,
                                                 std::size_t m, PartitionSums* out) {
  for (int k = 0; k < count; ++k)
    out[k] =
        laws ? partition_kernel<V, true>(s[k], laws + k, m) : partition_kernel<V, false>(s[k], nullptr, m);
}

template <class V>
[[gnu::always_inline]] inline FlippedSums flipped_kernel(const PartitionSlot& s, double at, double tie,
                                                         std::size_t m) {
  constexpr int H = kGroup / kLanes<V>;
  const V y = splat<V>(s.y), vat = splat<V>(at), vtie = splat<V>(tie);
  V num[H], den[H];
  for (int h = 0; h < H; ++h) num[h] = den[h] = V{};
  std::size_t l = 0;
  for (; l + kGroup <= m; l += kGroup) {
    for (int h = 0; h < H; ++h) {
      const std::size_t i = l + static_cast<std::size_t>(h * kLanes<V>);
      const V t = load<V>(s.theta + i), d = t - vat;
      const auto flip = (d <= vtie) & (-vtie <= d);  // |θ − at| <= tie
      const auto take_below = (t < y) ^ flip;
      const V w = take_below ? load<V>(s.below + i) : load<V>(s.above + i);
      num[h] += w * t;
      den[h] += w;
    }
  }
  FlippedSums r{total(num), total(den)};
  for (; l < m; ++l) {
    const bool flip = std::abs(s.theta[l] - at) <= tie;
    const double w = ((s.theta[l] < s.y) != flip) ? s.below[l] : s.above[l];
    r.num += w * s.theta[l];
    r.den += w;
  }
  return r;
}

template <class V>
[[gnu::always_inline]] inline void step_kernel(const LawSlot& law, std::size_t m) {
  const V rate = splat<V>(law.rate), low = splat<V>(law.low), high = splat<V>(law.high);
  std::size_t l = 0;
  for (; l + kLanes<V> <= m; l += kLanes<V>)
    store(law.theta + l, stepped(load<V>(law.theta + l), load<V>(law.weights + l), rate, low, high));
  for (; l < m; ++l) law.theta[l] = stepped(law.theta[l], law.weights[l], law);
}

/// Each row of seven as vectors that overlap on one element (a product written twice, the same
/// value both times): no padding, nothing past the row's end.
template <class V>
[[gnu::always_inline]] inline void grid_kernel(const double* a, const double* b, double* out) {
  constexpr int kSide = 7;
  constexpr int kLast = kSide - kLanes<V>;  // where the overlapping last vector starts
  V row[(kSide + kLanes<V> - 1) / kLanes<V>];
  constexpr int n = sizeof row / sizeof row[0];
  for (int v = 0; v < n; ++v) row[v] = load<V>(b + std::min(v * kLanes<V>, kLast));
  for (int i = 0; i < kSide; ++i) {
    const V ai = splat<V>(a[i]);
    for (int v = 0; v < n; ++v) store(out + kSide * i + std::min(v * kLanes<V>, kLast), ai * row[v]);
  }
}

void grid_portable(const double* a, const double* b, double* out) {
  grid_kernel<D2>(a, b, out);
}

void partition_portable(const PartitionSlot* s, const LawSlot* laws, int count, std::size_t m,
                        PartitionSums* out) {
  partition_any<D2>(s, laws, count, m, out);
}

FlippedSums flipped_portable(const PartitionSlot& s, double at, double tie, std::size_t m) {
  return flipped_kernel<D2>(s, at, tie, m);
}

void step_portable(const LawSlot* laws, int count, std::size_t m) {
  for (int k = 0; k < count; ++k) step_kernel<D2>(laws[k], m);
}

#if defined(__x86_64__)
[[gnu::target("avx2")]] void partition_avx2(const PartitionSlot* s, const LawSlot* laws, int count,
                                            std::size_t m, PartitionSums* out) {
  partition_any<D4>(s, laws, count, m, out);
}

[[gnu::target("avx2")]] FlippedSums flipped_avx2(const PartitionSlot& s, double at, double tie,
                                                 std::size_t m) {
  return flipped_kernel<D4>(s, at, tie, m);
}

[[gnu::target("avx2")]] void grid_avx2(const double* a, const double* b, double* out) {
  grid_kernel<D4>(a, b, out);
}

[[gnu::target("avx2")]] void step_avx2(const LawSlot* laws, int count, std::size_t m) {
  for (int k = 0; k < count; ++k) step_kernel<D4>(laws[k], m);
}

#endif

}  // namespace

void step_then_partition(Width width, const LawSlot* laws, const PartitionSlot* slots, int count,
                         std::size_t m, PartitionSums* out) {
#if defined(__x86_64__)
  if (width == Width::best && simd::has_avx2()) return partition_avx2(slots, laws, count, m, out);
#endif
  (void)width;
  partition_portable(slots, laws, count, m, out);
}

void partition(Width width, const PartitionSlot* slots, int count, std::size_t m, PartitionSums* out) {
  step_then_partition(width, nullptr, slots, count, m, out);
}

void step_then_partition(const LawSlot* laws, const PartitionSlot* slots, int count, std::size_t m,
                         PartitionSums* out) {
  step_then_partition(Width::best, laws, slots, count, m, out);
}

FlippedSums flipped_partition(Width width, const PartitionSlot& slot, double at, double tie, std::size_t m) {
#if defined(__x86_64__)
  if (width == Width::best && simd::has_avx2()) return flipped_avx2(slot, at, tie, m);
#endif
  (void)width;
  return flipped_portable(slot, at, tie, m);
}

FlippedSums flipped_partition(const PartitionSlot& slot, double at, double tie, std::size_t m) {
  return flipped_partition(Width::best, slot, at, tie, m);
}

void step_and_project(Width width, const LawSlot* laws, int count, std::size_t m) {
#if defined(__x86_64__)
  if (width == Width::best && simd::has_avx2()) return step_avx2(laws, count, m);
#endif
  (void)width;
  step_portable(laws, count, m);
}

void partition(const PartitionSlot* slots, int count, std::size_t m, PartitionSums* out) {
  partition(Width::best, slots, count, m, out);
}

void grid_product(Width width, const double* a, const double* b, double* out) {
#if defined(__x86_64__)
  if (width == Width::best && simd::has_avx2()) return grid_avx2(a, b, out);
#endif
  (void)width;
  grid_portable(a, b, out);
}

void grid_product(const double* a, const double* b, double* out) {
  grid_product(Width::best, a, b, out);
}

void step_and_project(const LawSlot* laws, int count, std::size_t m) {
  step_and_project(Width::best, laws, count, m);
}

}  // namespace octosim::control::rule_passes
