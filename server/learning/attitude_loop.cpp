#include "learning/attitude_loop.hpp"

#include <stdexcept>

namespace octosim::learning {

using control::Axis;

namespace {

// The cascade's tracking input of one subsystem (CascadeController), for the attitude axes.
control::SubsystemInput tracking(Axis a, const control::Measurement& m, double pos, double vel, double acc) {
  control::SubsystemInput in;
  in.y = m.pos(a);
  in.y_dot = m.rate(a);
  in.e = in.y - pos;
  in.e_dot = in.y_dot - vel;
  in.yd_ddot = acc;
  in.measurement = &m;
  return in;
}

}  // namespace

AttitudeLoop::AttitudeLoop(const control::ControllerConfig& c, double dt)
    : phi_filter_(c.command_filter.wn, c.command_filter.zeta, dt),
      theta_filter_(c.command_filter.wn, c.command_filter.zeta, dt) {
  if (c.type != control::ControllerType::it2_adaptive && c.type != control::ControllerType::t1_adaptive)
    throw std::invalid_argument("the attitude loop needs controller.type it2_adaptive or t1_adaptive");
  const control::AdaptiveConfig& ac = c.adaptive;
  const control::Footprint footprint{ac.fou, ac.fou_delta, c.type == control::ControllerType::t1_adaptive};
  // θ_g from the prior as make_adaptive_controller starts it: 1/Ix, 1/Iy, 1/Iz.
  const std::array<double, 3> prior_gain{1.0 / c.prior.Ix, 1.0 / c.prior.Iy, 1.0 / c.prior.Iz};
  for (int i = 0; i < 3; ++i) {
    const control::AdaptiveAxisConfig& axis = ac.axes[control::idx(Axis::phi) + static_cast<std::size_t>(i)];
    const double theta_f = ac.cold_start ? 0.0 : axis.theta_f_init;
    const double theta_g = ac.cold_start ? axis.theta_g_bounds[0] : axis.theta_g_init.value_or(prior_gain[i]);
    laws_[i] = std::make_unique<control::AdaptiveSubsystem>(axis, footprint, ac.type_reduction, theta_f,
                                                            theta_g, dt);
  }
}

std::array<double, 3> AttitudeLoop::compute(const control::Measurement& m, double phi_ref, double theta_ref,
                                            double psi_ref) {
  if (!started_) {  // as the cascade: the filters start where the vehicle is
    phi_filter_.reset(m.pos(Axis::phi));
    theta_filter_.reset(m.pos(Axis::theta));
    started_ = true;
  }
  phi_filter_.update(phi_ref);
  theta_filter_.update(theta_ref);
  const double u4 =
      laws_[0]
          ->compute(tracking(Axis::phi, m, phi_filter_.value(), phi_filter_.rate(), phi_filter_.accel()))
          .u;
  const double u5 = laws_[1]
                        ->compute(tracking(Axis::theta, m, theta_filter_.value(), theta_filter_.rate(),
                                           theta_filter_.accel()))
                        .u;
  control::SubsystemInput in_psi = tracking(Axis::psi, m, psi_ref, 0.0, 0.0);
  in_psi.e = control::wrap_pi(in_psi.e);
  const double u6 = laws_[2]->compute(in_psi).u;
  return {u4, u5, u6};
}

void AttitudeLoop::adapt(const std::array<double, 3>& achieved, const std::array<bool, 3>& limited) {
  for (int i = 0; i < 3; ++i) laws_[i]->adapt(achieved[i], limited[i]);
}

}  // namespace octosim::learning
