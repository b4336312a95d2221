#include "control/fuzzy/karnik_mendel_reducer.hpp"

#include <algorithm>
#include <array>

namespace octosim::control {

namespace {

using Column = std::array<double, kMaxRules>;

/// The firing vector of switch point k, (25): f̄ for the first k rules in scan order, f̲ after.
void switched_weights(const Column& lo, const Column& up, std::size_t m, std::size_t k, Column& w) {
  for (std::size_t i = 0; i < m; ++i) w[i] = i < k ? up[i] : lo[i];
}

/// Σ_i w_i (θ_i − θ_j): the sign of y − θ_j, times Σ w. Evaluated this way, and not as y − θ_j,
/// so that rule j's own weight drops out exactly: when one rule outweighs the rest by 1e100, y
/// rounds to its θ and y − θ_j says nothing, while this sum still sees the others.
double excess_over(const Column& th, const Column& w, std::size_t m, std::size_t j) {
  double s = 0.0;
  for (std::size_t i = 0; i < m; ++i) s += w[i] * (th[i] - th[j]);
  return s;
}

/// Step 2: the number of rules strictly below y (θ ascending, so a prefix). With `ties`, also the
/// rules at y.
std::size_t switch_point(const Column& th, const Column& w, std::size_t m, bool ties) {
  std::size_t lo = 0, hi = m;  // binary search for the first rule not below y
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    const double e = excess_over(th, w, m, mid);
    if (ties ? e >= 0.0 : e > 0.0) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  return lo;
}

double sum(const Column& v, std::size_t m) {
  double s = 0.0;
  for (std::size_t i = 0; i < m; ++i) s += v[i];
  return s;
}

}  // namespace

double KarnikMendelReducer::reduce(Bound bound, const RuleVector& theta, const FiringIntervals& f,
                                   RuleVector& xi) {
  const std::size_t m = f.size;
  order_.update(theta, m);
  const bool left = bound == Bound::left;
  const double sign = left ? 1.0 : -1.0;
  std::array<std::uint16_t, kMaxRules> rule;
  Column th, lo, up, w;
  for (std::size_t i = 0; i < m; ++i) {
    const std::size_t r = order_.at(left ? i : m - 1 - i);
    rule[i] = static_cast<std::uint16_t>(r);
    th[i] = sign * order_.key_at(left ? i : m - 1 - i);
    lo[i] = f.lower[r];
    up[i] = f.upper[r];
    w[i] = 0.5 * (lo[i] + up[i]);  // step 1: the mid-point firings
  }
  if (!(sum(w, m) > 0.0)) {  // no rule fires
    std::fill(xi.begin(), xi.begin() + static_cast<std::ptrdiff_t>(m), 0.0);
    return 0.0;
  }

  std::size_t k = switch_point(th, w, m, false);
  for (std::size_t iter = 0; iter < m + 2; ++iter) {
    switched_weights(lo, up, m, k, w);  // step 3
    if (!(sum(w, m) > 0.0)) {
      // Every rule that carried weight sits exactly at y, and none of them is at f̄: count the
      // ties as below y. All vertices with weight then give the same y.
      std::size_t with_ties = k;
      while (with_ties < m && th[with_ties] == th[k]) ++with_ties;
      k = with_ties;
      switched_weights(lo, up, m, k, w);
      break;
    }
    const std::size_t next = switch_point(th, w, m, false);
    if (next == k) break;  // step 4
    k = next;
  }
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < m; ++i) {
    num += w[i] * th[i];
    den += w[i];
  }
  for (std::size_t i = 0; i < m; ++i) xi[rule[i]] = w[i] / den;
  return sign * num / den;
}

}  // namespace octosim::control
