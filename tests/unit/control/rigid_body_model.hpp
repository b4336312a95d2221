#pragma once
/// A minimal plant for closed-loop controller tests: the dynamics (47) without drag, gyroscopic
/// terms or rotors (u3..u6 act directly), integrated by RK4. The control library does not link
/// the real plant (octosim_sim); this stand-in keeps the tests inside the layer.

#include <algorithm>
#include <array>
#include <cmath>

#include "control/controller.hpp"

namespace octosim::control::testing {

struct RigidBodyParams {
  double mass = 1.6;
  double Ix = 4.2e-2, Iy = 4.2e-2, Iz = 7.5e-2;
  double g = 9.81;
};

class RigidBodyModel {
 public:
  using State = std::array<double, 12>;  // x, dx, y, dy, z, dz, phi, dphi, theta, dtheta, psi, dpsi

  explicit RigidBodyModel(RigidBodyParams p) : p_(p) {}
  void set_params(RigidBodyParams p) { p_ = p; }

  /// Advances by dt under u = (u3, u4, u5, u6) and an acceleration disturbance w on x, y, z.
  void step(State& s, const std::array<double, 4>& u, const std::array<double, 3>& w, double dt) const {
    const State k1 = deriv(s, u, w);
    const State k2 = deriv(add(s, k1, dt / 2), u, w);
    const State k3 = deriv(add(s, k2, dt / 2), u, w);
    const State k4 = deriv(add(s, k3, dt), u, w);
    for (std::size_t i = 0; i < 12; ++i) s[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }

 private:
  static State add(const State& s, const State& k, double h) {
    State r;
    for (std::size_t i = 0; i < 12; ++i) r[i] = s[i] + h * k[i];
    return r;
  }

  State deriv(const State& s, const std::array<double, 4>& u, const std::array<double, 3>& w) const {
    const double phi = s[6], theta = s[8], psi = s[10];
    const double dphi = s[7], dtheta = s[9], dpsi = s[11];
    const double u1 = std::cos(phi) * std::sin(theta) * std::cos(psi) + std::sin(phi) * std::sin(psi);
    const double u2 = std::cos(phi) * std::sin(theta) * std::sin(psi) - std::sin(phi) * std::cos(psi);
    State d{};
    d[0] = s[1];
    d[1] = u[0] / p_.mass * u1 + w[0];
    d[2] = s[3];
    d[3] = u[0] / p_.mass * u2 + w[1];
    d[4] = s[5];
    d[5] = std::cos(phi) * std::cos(theta) / p_.mass * u[0] - p_.g + w[2];
    d[6] = dphi;
    d[7] = (p_.Iy - p_.Iz) / p_.Ix * dtheta * dpsi + u[1] / p_.Ix;
    d[8] = dtheta;
    d[9] = (p_.Iz - p_.Ix) / p_.Iy * dphi * dpsi + u[2] / p_.Iy;
    d[10] = dpsi;
    d[11] = (p_.Ix - p_.Iy) / p_.Iz * dphi * dtheta + u[3] / p_.Iz;
    return d;
  }

  RigidBodyParams p_;
};

/// Quintic blend from 0 to `to` over [start, start + duration]: value, rate, acceleration.
inline AxisReference smooth_step(double t, double start, double duration, double to) {
  const double tau = std::clamp((t - start) / duration, 0.0, 1.0);
  const double inside = (t > start && t < start + duration) ? 1.0 : 0.0;
  const double p = tau * tau * tau * (10 - 15 * tau + 6 * tau * tau);
  const double dp = 30 * tau * tau * (1 - tau) * (1 - tau) / duration * inside;
  const double ddp = 60 * tau * (1 - tau) * (1 - 2 * tau) / (duration * duration) * inside;
  return {to * p, to * dp, to * ddp};
}

/// The paper-like reference of docs/model.md §4, shortened: z at 0 s, x at 4 s, y at 8 s,
/// ψ at 12 s, each a 4 s blend.
inline Reference step_reference(double t) {
  Reference r;
  r.z = smooth_step(t, 0.0, 4.0, 1.0);
  r.x = smooth_step(t, 4.0, 4.0, 1.0);
  r.y = smooth_step(t, 8.0, 4.0, 1.0);
  r.psi = smooth_step(t, 12.0, 4.0, 0.3);
  return r;
}

struct FlightResult {
  double max_position_error_late = 0.0;  ///< max |e| over x, y, z after `settle`
  double max_yaw_error_late = 0.0;
  double max_abs_u = 0.0;
  bool finite = true;
  RigidBodyModel::State final_state{};
};

/// Flies `controller` for `duration` at dt = 1 ms from hover at the origin; the plant's params
/// switch to `changed` at `change_time` and a wind (accelerations) blows in [wind_from, wind_to).
template <class Ctrl>
FlightResult fly(Ctrl& controller, double duration, double settle, RigidBodyParams nominal,
                 RigidBodyParams changed, double change_time, double wind_from = 1e9, double wind_to = 1e9) {
  constexpr double kDt = 1e-3;
  RigidBodyModel plant(nominal);
  RigidBodyModel::State s{};
  FlightResult res;
  const int steps = static_cast<int>(std::lround(duration / kDt));
  for (int n = 0; n < steps; ++n) {
    const double t = n * kDt;
    if (t >= change_time) plant.set_params(changed);
    Measurement m;
    m.v = s;
    const Reference r = step_reference(t);
    const ControlOutput out = controller.compute(t, m, r);
    AllocationFeedback fb;
    fb.achieved = {out.u[2], out.u[3], out.u[4], out.u[5]};
    controller.adapt(fb);
    const double wind = (t >= wind_from && t < wind_to) ? 0.5 * std::sin(0.7 * t) + 0.3 : 0.0;
    plant.step(s, fb.achieved, {wind, wind, wind}, kDt);
    for (double u : out.u) res.max_abs_u = std::max(res.max_abs_u, std::fabs(u));
    for (double v : s) res.finite = res.finite && std::isfinite(v);
    if (!res.finite) break;
    if (t >= settle) {
      res.max_position_error_late = std::max({res.max_position_error_late, std::fabs(s[0] - r.x.pos),
                                              std::fabs(s[2] - r.y.pos), std::fabs(s[4] - r.z.pos)});
      res.max_yaw_error_late = std::max(res.max_yaw_error_late, std::fabs(s[10] - r.psi.pos));
    }
  }
  res.final_state = s;
  return res;
}

}  // namespace octosim::control::testing
