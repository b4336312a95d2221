#include "sim/reference.hpp"

#include <algorithm>
#include <cmath>

namespace octosim::sim {

Blend quintic_blend(double t, double t0, double duration) {
  if (t <= t0) return {0.0, 0.0, 0.0};
  if (t >= t0 + duration) return {1.0, 0.0, 0.0};
  const double tau = (t - t0) / duration;
  const double t2 = tau * tau, t3 = t2 * tau;
  return {10 * t3 - 15 * t3 * tau + 6 * t3 * t2, (30 * t2 - 60 * t3 + 30 * t2 * t2) / duration,
          (60 * tau - 180 * t2 + 120 * t3) / (duration * duration)};
}

Reference::Reference(const ReferenceConfig& config, const std::array<double, kRefAxes>& start)
    : config_(config), start_(start) {
  std::stable_sort(config_.steps.begin(), config_.steps.end(),
                   [](const ReferenceStep& a, const ReferenceStep& b) { return a.t < b.t; });
}

namespace {
// p = σ h with σ a blend: product rule up to the second derivative.
void faded(const Blend& b, double h, double dh, double ddh, double& p, double& v, double& a) {
  p = b.s * h;
  v = b.ds * h + b.s * dh;
  a = b.dds * h + 2 * b.ds * dh + b.s * ddh;
}
}  // namespace

ReferenceSample Reference::base(double t) const {
  ReferenceSample r;
  r.pos = start_;
  switch (config_.type) {
    case ReferenceType::steps: {
      std::array<double, kRefAxes> last = start_;
      for (const ReferenceStep& s : config_.steps) {
        const Blend b = quintic_blend(t, s.t, s.duration);
        const double delta = s.to - last[s.axis];
        r.pos[s.axis] += delta * b.s;
        r.vel[s.axis] += delta * b.ds;
        r.acc[s.axis] += delta * b.dds;
        last[s.axis] = s.to;
      }
      break;
    }
    case ReferenceType::hover: {
      const Blend b = quintic_blend(t, config_.t_start, config_.climb);
      for (int i = 0; i < kRefAxes; ++i) {
        const double delta = config_.target[i] - start_[i];
        r.pos[i] += delta * b.s;
        r.vel[i] = delta * b.ds;
        r.acc[i] = delta * b.dds;
      }
      break;
    }
    case ReferenceType::helix:
    case ReferenceType::figure8: {
      const Blend b = quintic_blend(t, 0.0, config_.ramp);
      const double w = config_.omega, sw = std::sin(w * t), cw = std::cos(w * t);
      double p, v, a;
      if (config_.type == ReferenceType::helix) {
        const double rr = config_.radius;
        faded(b, rr * sw, rr * w * cw, -rr * w * w * sw, p, v, a);
        r.pos[kRefX] += p, r.vel[kRefX] = v, r.acc[kRefX] = a;
        faded(b, rr * (1 - cw), rr * w * sw, rr * w * w * cw, p, v, a);
        r.pos[kRefY] += p, r.vel[kRefY] = v, r.acc[kRefY] = a;
        faded(b, config_.altitude - start_[kRefZ] + config_.climb_rate * t, config_.climb_rate, 0.0, p, v, a);
      } else {
        const double ax = config_.radius, ay = config_.width, s2 = std::sin(2 * w * t),
                     c2 = std::cos(2 * w * t);
        faded(b, ax * sw, ax * w * cw, -ax * w * w * sw, p, v, a);
        r.pos[kRefX] += p, r.vel[kRefX] = v, r.acc[kRefX] = a;
        faded(b, ay * s2, 2 * ay * w * c2, -4 * ay * w * w * s2, p, v, a);
        r.pos[kRefY] += p, r.vel[kRefY] = v, r.acc[kRefY] = a;
        faded(b, config_.altitude - start_[kRefZ], 0.0, 0.0, p, v, a);
      }
      r.pos[kRefZ] += p, r.vel[kRefZ] = v, r.acc[kRefZ] = a;
      break;
    }
    case ReferenceType::waypoints: {
      std::array<double, kRefAxes> from = start_;
      double t_from = 0.0;
      for (const Waypoint& wp : config_.waypoints) {
        if (t < wp.t) {
          const Blend b = quintic_blend(t, t_from, wp.t - t_from);
          for (int i = 0; i < kRefAxes; ++i) {
            const double delta = wp.pos[i] - from[i];
            r.pos[i] = from[i] + delta * b.s;
            r.vel[i] = delta * b.ds;
            r.acc[i] = delta * b.dds;
          }
          return r;
        }
        from = wp.pos;
        t_from = wp.t;
      }
      r.pos = from;
      break;
    }
  }
  return r;
}

ReferenceSample Reference::at(double t) const {
  if (!override_ || t < override_->t0) return base(t);
  // Blend from the reference's state at t0 (including its motion, faded out) to the target.
  const Override& o = *override_;
  const Blend b = quintic_blend(t, o.t0, o.duration);
  ReferenceSample r;
  const double dt = t - o.t0;
  const Blend fade = {1.0 - b.s, -b.ds, -b.dds};
  for (int i = 0; i < kRefAxes; ++i) {
    // The starting motion continues linearly (pos + vel·dt) and is faded out by (1 − s).
    double p, v, a;
    faded(fade, o.from.pos[i] + o.from.vel[i] * dt, o.from.vel[i], 0.0, p, v, a);
    r.pos[i] = p + o.to[i] * b.s;
    r.vel[i] = v + o.to[i] * b.ds;
    r.acc[i] = a + o.to[i] * b.dds;
  }
  return r;
}

void Reference::move_to(double t0, const std::array<double, kRefAxes>& target, double blend) {
  Override o{t0, std::max(blend, 1e-3), at(t0), target};
  override_ = o;
}

std::optional<StepInfo> Reference::last_step(int axis) const {
  std::optional<StepInfo> out;
  switch (config_.type) {
    case ReferenceType::steps: {
      double last = start_[axis];
      for (const ReferenceStep& s : config_.steps) {
        if (s.axis != axis) continue;
        if (s.to != last) out = StepInfo{s.t, s.t + s.duration, last, s.to};
        last = s.to;
      }
      break;
    }
    case ReferenceType::hover:
      if (config_.target[axis] != start_[axis])
        out = StepInfo{config_.t_start, config_.t_start + config_.climb, start_[axis], config_.target[axis]};
      break;
    case ReferenceType::waypoints: {
      double last = start_[axis], t_from = 0.0;
      for (const Waypoint& wp : config_.waypoints) {
        if (wp.pos[axis] != last) out = StepInfo{t_from, wp.t, last, wp.pos[axis]};
        last = wp.pos[axis];
        t_from = wp.t;
      }
      break;
    }
    case ReferenceType::helix:
    case ReferenceType::figure8:
      break;
  }
  return out;
}

}  // namespace octosim::sim
