#include "learning/attitude_loop.hpp"

#include <stdexcept>

#include "control/adaptive_controller.hpp"
#include "control/subsystem_law.hpp"

namespace octosim::learning {

using control::Axis;

AttitudeLoop::AttitudeLoop(const control::ControllerConfig& c, double dt)
    : phi_filter_(c.command_filter.wn, c.command_filter.zeta, dt),
      theta_filter_(c.command_filter.wn, c.command_filter.zeta, dt) {
  if (c.type != control::ControllerType::it2_adaptive && c.type != control::ControllerType::t1_adaptive)
    throw std::invalid_argument("the attitude loop needs controller.type it2_adaptive or t1_adaptive");
  for (std::size_t i = 0; i < laws_.size(); ++i) {
    laws_[i] = control::make_adaptive_subsystem(c, static_cast<Axis>(control::idx(Axis::phi) + i), dt);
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
  const double u4 = laws_[0]
                        ->compute(control::tracking_input(Axis::phi, m, phi_filter_.value(),
                                                          phi_filter_.rate(), phi_filter_.accel()))
                        .u;
  const double u5 = laws_[1]
                        ->compute(control::tracking_input(Axis::theta, m, theta_filter_.value(),
                                                          theta_filter_.rate(), theta_filter_.accel()))
                        .u;
  control::SubsystemInput in_psi = control::tracking_input(Axis::psi, m, psi_ref, 0.0, 0.0);
  in_psi.e = control::wrap_pi(in_psi.e);
  const double u6 = laws_[2]->compute(in_psi).u;
  return {u4, u5, u6};
}

void AttitudeLoop::adapt(const std::array<double, 3>& achieved, const std::array<bool, 3>& limited) {
  for (int i = 0; i < 3; ++i) laws_[i]->adapt(achieved[i], limited[i]);
}

}  // namespace octosim::learning
