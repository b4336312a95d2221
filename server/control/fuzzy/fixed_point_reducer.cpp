#include "control/fuzzy/fixed_point_reducer.hpp"

#include <cmath>

#include "control/fuzzy/rule_passes.hpp"

namespace octosim::control {

namespace {

constexpr int kMaxIterations = 64;  // KM needs at most M + 1 partitions; more means a rounding cycle
constexpr double kTieTolerance = 1e-12;

using rule_passes::PartitionSlot;
using rule_passes::PartitionSums;

struct Sides {
  const RuleVector& below;  // the firing a rule with θ < y takes
  const RuleVector& above;
};

Sides sides(Bound bound, const FiringIntervals& f) {
  return bound == Bound::left ? Sides{f.upper, f.lower} : Sides{f.lower, f.upper};
}

enum class Verdict { settled, moved, unsure };

/// What the pass at y says about next = num / den.
Verdict judge(const PartitionSums& p, const PartitionSlot& slot, std::size_t m, bool crisp, double& next) {
  if (!(p.den > 0.0)) return Verdict::unsure;
  next = p.num / p.den;
  if (crisp) return Verdict::settled;  // every partition gives this y
  // Settled when no θ lies between y and next: both induce the same partition, so next = F(next).
  // The pass found the nearest θ on either side of y, so that is below_max < next <= above_min.
  // A step within rounding of y is settled too (near-equal θ would otherwise cycle on rounding);
  // the tie check then decides if that is safe.
  const double tie = kTieTolerance * (1.0 + std::abs(next));
  const bool moved = !(p.below_max < next && next <= p.above_min);
  if (moved && std::abs(next - slot.y) > tie) return Verdict::moved;
  // A rule whose θ rounds to next sits on an undecidable side. When it outweighs the rest by
  // many orders its side decides y (rounding hides the others' tiny pull), so if moving the
  // tied rules across changes y, the exact scan settles it. The nearest θ are the pass's.
  const bool tied = next - p.below_max <= tie || p.above_min - next <= tie;
  if (!tied) return Verdict::settled;
  const auto [num, den] = rule_passes::flipped_partition(slot, next, tie, m);
  return den > 0.0 && std::abs(num / den - next) <= 1e-2 * tie ? Verdict::settled : Verdict::unsure;
}

}  // namespace

double FixedPointReducer::remember(double y) {
  previous_ = y;
  warm_ = std::isfinite(y);
  return y;
}

double FixedPointReducer::reduce(Bound bound, const RuleVector& theta, const FiringIntervals& f,
                                 RuleVector& xi) {
  const std::size_t m = f.size;
  const Sides s = sides(bound, f);

  double y = previous_;
  if (!warm_) {  // KM's start: the centre of the firing intervals
    double n = 0.0, d = 0.0;
    for (std::size_t l = 0; l < m; ++l) {
      const double w = 0.5 * (s.below[l] + s.above[l]);
      n += w * theta[l];
      d += w;
    }
    if (!(d > 0.0)) return fallback_.reduce(bound, theta, f, xi);
    y = n / d;
  }
  return settle_from(y, bound, theta, f, xi);
}

double FixedPointReducer::exact(Bound bound, const RuleVector& theta, const FiringIntervals& f,
                                RuleVector& xi) {
  return remember(fallback_.reduce(bound, theta, f, xi));
}

double FixedPointReducer::settle_from(double y, Bound bound, const RuleVector& theta,
                                      const FiringIntervals& f, RuleVector& xi) {
  const std::size_t m = f.size;
  const Sides s = sides(bound, f);
  for (int iter = 0; iter < kMaxIterations; ++iter) {
    const PartitionSlot slot{theta.data(), s.below.data(), s.above.data(), y, xi.data()};
    PartitionSums p;
    rule_passes::partition(&slot, 1, m, &p);
    double next = 0.0;
    const Verdict v = judge(p, slot, m, f.crisp, next);
    if (v == Verdict::moved) {
      y = next;
      continue;
    }
    if (v == Verdict::unsure) break;
    const double inv = 1.0 / p.den;
    for (std::size_t l = 0; l < m; ++l) xi[l] *= inv;  // the pass wrote the weights
    return remember(next);
  }
  return exact(bound, theta, f, xi);
}

void FixedPointReducer::reduce_four(std::array<FixedPointReducer, 4>& reducers,
                                    const std::array<Bound, 4>& bounds,
                                    const std::array<const RuleVector*, 4>& theta, const FiringIntervals& f,
                                    std::array<double, 4>& y, std::array<double, 4>& scale,
                                    std::array<RuleVector, 4>& weights, const rule_passes::LawSlot* pending) {
  const std::size_t m = f.size;
  scale.fill(1.0);
  if (!(reducers[0].warm_ && reducers[1].warm_ && reducers[2].warm_ && reducers[3].warm_)) {
    if (pending) rule_passes::step_and_project(pending, 4, m);
    for (std::size_t k = 0; k < 4; ++k) y[k] = reducers[k].reduce(bounds[k], *theta[k], f, weights[k]);
    return;
  }
  std::array<PartitionSlot, 4> slots;
  for (std::size_t k = 0; k < 4; ++k) {
    const Sides s = sides(bounds[k], f);
    slots[k] = {theta[k]->data(), s.below.data(), s.above.data(), reducers[k].previous_, weights[k].data()};
  }
  std::array<PartitionSums, 4> p;
  if (pending)
    rule_passes::step_then_partition(pending, slots.data(), 4, m, p.data());
  else
    rule_passes::partition(slots.data(), 4, m, p.data());
  for (std::size_t k = 0; k < 4; ++k) {
    double next = 0.0;
    switch (judge(p[k], slots[k], m, f.crisp, next)) {
      case Verdict::settled:
        y[k] = reducers[k].remember(next);
        scale[k] = 1.0 / p[k].den;
        break;
      case Verdict::moved:  // on from where this pass got to
        y[k] = reducers[k].settle_from(next, bounds[k], *theta[k], f, weights[k]);
        break;
      case Verdict::unsure:
        y[k] = reducers[k].exact(bounds[k], *theta[k], f, weights[k]);
        break;
    }
  }
}

}  // namespace octosim::control
