#include "control/controller_factory.hpp"

#include <stdexcept>

#include "control/adaptive_controller.hpp"
#include "control/pid_controller.hpp"
#include "control/smc_controller.hpp"

namespace octosim::control {

std::unique_ptr<Controller> make_controller(const ControllerConfig& config, double dt_control) {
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

}  // namespace octosim::control
