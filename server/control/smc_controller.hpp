#pragma once
/// The sliding mode baseline (smc, docs/model.md §9): six SmcSubsystems on the prior's
/// nominal model, in the same cascade as the adaptive controller.

#include <memory>

#include "control/controller.hpp"
#include "control/controller_config.hpp"

namespace octosim::control {

/// @throws std::invalid_argument on an invalid parameter (config.smc, tilt_max, command_filter).
std::unique_ptr<Controller> make_smc_controller(const ControllerConfig& config, double dt_control);

}  // namespace octosim::control
