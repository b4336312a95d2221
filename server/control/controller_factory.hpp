#pragma once
#include <memory>

#include "control/controller.hpp"
#include "control/controller_config.hpp"

namespace octosim::control {

/// Builds the controller a config names, running at dt_control seconds a step.
std::unique_ptr<Controller> make_controller(const ControllerConfig& config, double dt_control);

}  // namespace octosim::control
