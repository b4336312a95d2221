#include "control/pid_controller.hpp"

#include <algorithm>
#include <cmath>

#include "control/subsystem_internals.hpp"

namespace octosim::control {

namespace {
constexpr double kMinCosTilt = 0.5;  // keeps u3 finite if the vehicle is knocked far over
}

PidController::PidController(const ControllerConfig& config, double dt_control)
    : gains_(config.pid),
      prior_(config.prior),
      tilt_max_(config.tilt_max),
      dt_(dt_control),
      phi_filter_(config.command_filter.wn, config.command_filter.zeta, dt_control),
      theta_filter_(config.command_filter.wn, config.command_filter.zeta, dt_control) {}

double PidController::channel(Axis a, double e, double e_dot, double feed_forward) {
  const PidAxisConfig& g = gains_.axes[idx(a)];
  double& integral = integral_[idx(a)];
  integral += e * dt_;
  // Anti-windup: the integral term's contribution stays within ±i_limit.
  if (g.ki > 0.0) integral = std::clamp(integral, -g.i_limit / g.ki, g.i_limit / g.ki);
  const double accel = feed_forward - g.kp * e - g.kd * e_dot - g.ki * integral;
  last_[idx(a)] = {e, e_dot, feed_forward, accel};
  return accel;
}

bool PidController::internals(Axis axis, SubsystemInternals& out) const {
  const PidAxisConfig& g = gains_.axes[idx(axis)];
  const Channel& ch = last_[idx(axis)];
  out.kind = InternalsKind::pid;
  out.axis = axis;
  out.e = ch.e;
  out.e_dot = ch.e_dot;
  out.has_s = false;
  out.s = 0.0;
  out.c = 0.0;
  out.u = last_u_[idx(axis)];
  out.n_terms = 0;
  out.add_term("p", -g.kp * ch.e);
  out.add_term("i", -g.ki * integral_[idx(axis)]);
  out.add_term("d", -g.kd * ch.e_dot);
  out.add_term("feed_forward", ch.feed_forward);
  out.add_term("accel", ch.accel);
  out.add_term("kp", g.kp);
  out.add_term("ki", g.ki);
  out.add_term("kd", g.kd);
  return true;
}

ControlOutput PidController::compute(double /*t*/, const Measurement& m, const Reference& r) {
  ControlOutput out;
  const double ax = channel(Axis::x, m.pos(Axis::x) - r.x.pos, m.rate(Axis::x) - r.x.vel, r.x.acc);
  const double ay = channel(Axis::y, m.pos(Axis::y) - r.y.pos, m.rate(Axis::y) - r.y.vel, r.y.acc);
  const double az = channel(Axis::z, m.pos(Axis::z) - r.z.pos, m.rate(Axis::z) - r.z.vel, r.z.acc);

  const double phi = m.pos(Axis::phi), theta = m.pos(Axis::theta), psi = m.pos(Axis::psi);
  const double cos_tilt = std::max(std::cos(phi) * std::cos(theta), kMinCosTilt);
  const double u3 = std::max(prior_.mass * (prior_.g + az) / cos_tilt, 0.0);
  const double thrust_for_tilt = std::max(u3, 1e-6);
  const TiltCommand tilt =
      invert_tilt(prior_.mass * ax / thrust_for_tilt, prior_.mass * ay / thrust_for_tilt, psi, tilt_max_);
  phi_filter_.update(tilt.phi_d);
  theta_filter_.update(tilt.theta_d);

  const double alpha_phi = channel(Axis::phi, phi - phi_filter_.value(),
                                   m.rate(Axis::phi) - phi_filter_.rate(), phi_filter_.accel());
  const double alpha_theta = channel(Axis::theta, theta - theta_filter_.value(),
                                     m.rate(Axis::theta) - theta_filter_.rate(), theta_filter_.accel());
  const double alpha_psi =
      channel(Axis::psi, wrap_pi(psi - r.psi.pos), m.rate(Axis::psi) - r.psi.vel, r.psi.acc);

  out.u = {tilt.u1, tilt.u2, u3, prior_.Ix * alpha_phi, prior_.Iy * alpha_theta, prior_.Iz * alpha_psi};
  out.phi_d = phi_filter_.value();
  out.theta_d = theta_filter_.value();
  last_u_ = out.u;
  return out;
}

}  // namespace octosim::control
