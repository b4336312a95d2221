#include "control/smc_controller.hpp"

#include "control/cascade_controller.hpp"
#include "control/smc_subsystem.hpp"

namespace octosim::control {

std::unique_ptr<Controller> make_smc_controller(const ControllerConfig& config, double dt_control) {
  CascadeController::Laws laws;
  for (std::size_t i = 0; i < kAxes; ++i) {
    laws[i] = std::make_unique<SmcSubsystem>(static_cast<Axis>(i), config.smc.axes[i], config.smc.switching,
                                             config.prior);
  }
  return std::make_unique<CascadeController>(std::move(laws), config.tilt_max, config.command_filter,
                                             dt_control);
}

}  // namespace octosim::control
