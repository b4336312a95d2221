#include "control/cascade_controller.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "control/subsystem_internals.hpp"

namespace octosim::control {

namespace {

const CommandFilterConfig& validated(const CommandFilterConfig& f, double dt) {
  if (!(f.wn > 0.0) || !(f.zeta > 0.0) || !std::isfinite(f.wn) || !std::isfinite(f.zeta)) {
    throw std::invalid_argument("CascadeController: command_filter needs wn > 0 and zeta > 0");
  }
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw std::invalid_argument("CascadeController: dt must be positive");
  return f;
}

}  // namespace

CascadeController::CascadeController(Laws laws, double tilt_max, const CommandFilterConfig& filter,
                                     double dt_control)
    : laws_(std::move(laws)),
      tilt_max_(tilt_max),
      phi_filter_(validated(filter, dt_control).wn, filter.zeta, dt_control),
      theta_filter_(filter.wn, filter.zeta, dt_control) {
  for (const auto& law : laws_) {
    if (!law) throw std::invalid_argument("CascadeController: every axis needs a law");
  }
  if (!(tilt_max > 0.0 && tilt_max < std::numbers::pi / 2)) {
    throw std::invalid_argument("CascadeController: tilt_max must be in (0, pi/2)");
  }
}

ControlOutput CascadeController::compute(double /*t*/, const Measurement& m, const Reference& r) {
  ControlOutput out;
  auto run = [&](Axis a, SubsystemInput in) {
    const SubsystemOutput o = laws_[idx(a)]->compute(in);
    out.s[idx(a)] = o.s;
    out.f_hat[idx(a)] = o.f_hat;
    out.g_hat[idx(a)] = o.g_hat;
    out.f_yl[idx(a)] = o.f_yl;
    out.f_yr[idx(a)] = o.f_yr;
    out.g_yl[idx(a)] = o.g_yl;
    out.g_yr[idx(a)] = o.g_yr;
    return o.u;
  };

  // Altitude first: its thrust is the gain of the horizontal subsystems, (47).
  const double u3 = run(Axis::z, tracking_input(Axis::z, m, r.z.pos, r.z.vel, r.z.acc));
  SubsystemInput in_x = tracking_input(Axis::x, m, r.x.pos, r.x.vel, r.x.acc);
  SubsystemInput in_y = tracking_input(Axis::y, m, r.y.pos, r.y.vel, r.y.acc);
  in_x.u3 = in_y.u3 = u3;
  const double u1 = run(Axis::x, in_x);
  const double u2 = run(Axis::y, in_y);

  // (u1, u2) → desired roll and pitch (exact inversion, tilt limit), then the command filters.
  tilt_ = invert_tilt(u1, u2, m.pos(Axis::psi), tilt_max_);
  if (!started_) {  // start the filters where the vehicle is, not at a jump
    phi_filter_.reset(m.pos(Axis::phi));
    theta_filter_.reset(m.pos(Axis::theta));
    started_ = true;
  }
  phi_filter_.update(tilt_.phi_d);
  theta_filter_.update(tilt_.theta_d);

  const double u4 = run(
      Axis::phi, tracking_input(Axis::phi, m, phi_filter_.value(), phi_filter_.rate(), phi_filter_.accel()));
  const double u5 = run(Axis::theta, tracking_input(Axis::theta, m, theta_filter_.value(),
                                                    theta_filter_.rate(), theta_filter_.accel()));
  SubsystemInput in_psi = tracking_input(Axis::psi, m, r.psi.pos, r.psi.vel, r.psi.acc);
  in_psi.e = wrap_pi(in_psi.e);  // the short way round
  const double u6 = run(Axis::psi, in_psi);

  out.u = {tilt_.u1, tilt_.u2, u3, u4, u5, u6};
  out.phi_d = phi_filter_.value();
  out.theta_d = theta_filter_.value();
  return out;
}

void CascadeController::adapt(const AllocationFeedback& feedback) {
  const auto& lim = feedback.limited;
  laws_[idx(Axis::z)]->adapt(feedback.achieved[0], lim[idx(Axis::z)]);
  laws_[idx(Axis::x)]->adapt(tilt_.u1, tilt_.clamped || lim[idx(Axis::x)]);
  laws_[idx(Axis::y)]->adapt(tilt_.u2, tilt_.clamped || lim[idx(Axis::y)]);
  laws_[idx(Axis::phi)]->adapt(feedback.achieved[1], lim[idx(Axis::phi)]);
  laws_[idx(Axis::theta)]->adapt(feedback.achieved[2], lim[idx(Axis::theta)]);
  laws_[idx(Axis::psi)]->adapt(feedback.achieved[3], lim[idx(Axis::psi)]);
}

bool CascadeController::internals(Axis axis, SubsystemInternals& out) const {
  if (!laws_[idx(axis)]->internals(out)) return false;
  out.axis = axis;
  return true;
}

}  // namespace octosim::control
