#include "control/adaptive_controller.hpp"

#include <stdexcept>

#include "control/adaptive_subsystem.hpp"
#include "control/cascade_controller.hpp"

namespace octosim::control {

double prior_theta_g(Axis a, const Prior& p) {
  switch (a) {
    case Axis::x:
    case Axis::y:
      return p.g;  // b1 = u3/m with u3 = m g
    case Axis::z:
      return 1.0 / p.mass;  // b3 at level attitude
    case Axis::phi:
      return 1.0 / p.Ix;
    case Axis::theta:
      return 1.0 / p.Iy;
    case Axis::psi:
      return 1.0 / p.Iz;
  }
  return 1.0;
}

std::unique_ptr<AdaptiveSubsystem> make_adaptive_subsystem(const ControllerConfig& config, Axis a,
                                                           double dt_control) {
  if (config.type != ControllerType::it2_adaptive && config.type != ControllerType::t1_adaptive) {
    throw std::invalid_argument("make_adaptive_controller: type must be it2_adaptive or t1_adaptive");
  }
  const AdaptiveConfig& ac = config.adaptive;
  const Footprint footprint{ac.fou, ac.fou_delta, config.type == ControllerType::t1_adaptive};
  const AdaptiveAxisConfig& axis = ac.axes[idx(a)];
  const double theta_f = ac.cold_start ? 0.0 : axis.theta_f_init;
  const double theta_g =
      ac.cold_start ? axis.theta_g_bounds[0] : axis.theta_g_init.value_or(prior_theta_g(a, config.prior));
  return std::make_unique<AdaptiveSubsystem>(axis, footprint, ac.type_reduction, theta_f, theta_g,
                                             dt_control);
}

std::unique_ptr<Controller> make_adaptive_controller(const ControllerConfig& config, double dt_control) {
  CascadeController::Laws laws;
  for (std::size_t i = 0; i < kAxes; ++i)
    laws[i] = make_adaptive_subsystem(config, static_cast<Axis>(i), dt_control);
  return std::make_unique<CascadeController>(std::move(laws), config.tilt_max, config.command_filter,
                                             dt_control);
}

}  // namespace octosim::control
