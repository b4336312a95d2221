#include "control/controller_factory.hpp"

#include <stdexcept>

#include "control/pid_controller.hpp"

namespace octosim::control {

std::unique_ptr<Controller> make_controller(const ControllerConfig& config, double dt_control) {
  switch (config.type) {
    case ControllerType::pid:
      return std::make_unique<PidController>(config, dt_control);
    case ControllerType::it2_adaptive:
    case ControllerType::t1_adaptive:
    case ControllerType::smc:
      break;
  }
  throw std::invalid_argument("controller type not built yet");
}

}  // namespace octosim::control
