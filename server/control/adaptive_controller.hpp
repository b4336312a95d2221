#pragma once
/// The paper's controller (it2_adaptive) and its type-1 twin (t1_adaptive), docs/model.md
/// §7, §9: six AdaptiveSubsystems in a CascadeController.

#include <memory>

#include "control/adaptive_subsystem.hpp"
#include "control/controller.hpp"
#include "control/controller_config.hpp"

namespace octosim::control {

/// θ_g's initial value on axis a from the prior, the g of (47) at hover: g for x, y (u3/m at
/// hover), 1/m for z, 1/Ix, 1/Iy, 1/Iz for φ, θ, ψ.
double prior_theta_g(Axis a, const Prior& p);

/// Builds the adaptive cascade config.type names (it2_adaptive: the footprint of
/// config.adaptive.fou; t1_adaptive: type-1 Gaussians, lower = upper). Initial consequents:
/// θ_F = theta_f_init and θ_g = theta_g_init, or when theta_g_init is empty the prior's value:
/// g for x, y (u3/m at hover), 1/m for z, 1/Ix, 1/Iy, 1/Iz for φ, θ, ψ; with cold_start, θ_F = 0
/// and θ_g at its lower bound.
/// @throws std::invalid_argument for another type or an invalid parameter.
std::unique_ptr<Controller> make_adaptive_controller(const ControllerConfig& config, double dt_control);

/// One subsystem of that cascade, axis a, with the same gains, footprint and initial consequents
/// (for a loop that flies some of the subsystems on their own, as an environment's attitude level).
/// @throws std::invalid_argument as make_adaptive_controller.
std::unique_ptr<AdaptiveSubsystem> make_adaptive_subsystem(const ControllerConfig& config, Axis a,
                                                           double dt_control);

}  // namespace octosim::control
