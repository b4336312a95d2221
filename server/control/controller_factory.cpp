#include "control/controller_factory.hpp"

#include <stdexcept>

#include "control/adaptive_controller.hpp"
#include "control/flight_stack.hpp"
#include "control/pid_controller.hpp"
#include "control/smc_controller.hpp"

namespace octosim::control {

namespace {

std::unique_ptr<Controller> make_law(const ControllerConfig& config, double dt_control) {
  switch (config.type) {
    case ControllerType::pid:
      return std::make_unique<PidController>(config, dt_control);
    case ControllerType::it2_adaptive:
    case ControllerType::t1_adaptive:
      return make_adaptive_controller(config, dt_control);
    case ControllerType::smc:
      return make_smc_controller(config, dt_control);
  }
  throw std::invalid_argument("unknown controller type");
}

}  // namespace

std::unique_ptr<Controller> make_controller(const ControllerConfig& config, double dt_control) {
  // Off, the law is built from the config as given and flies the measurement untouched.
  return with_flight_stack(make_law(with_boundary_layer(config), dt_control), config.stack, dt_control,
                           config.prior);
}

}  // namespace octosim::control
