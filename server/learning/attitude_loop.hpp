#pragma once
/// The attitude action level's inner loop: the adaptive controller's own φ, θ, ψ subsystems
/// (control::AdaptiveSubsystem, the config's controller.adaptive gains and footprint) behind the
/// cascade's command filters on φ and θ, as CascadeController flies them below its position
/// loops. The collective thrust u3 comes from the action instead of the z loop. The flight
/// stack's filters (controller.stack) are not in this loop.

#include <array>
#include <memory>

#include "control/adaptive_subsystem.hpp"
#include "control/attitude_command.hpp"
#include "control/controller.hpp"
#include "control/controller_config.hpp"

namespace octosim::learning {

class AttitudeLoop {
 public:
  /// @throws std::invalid_argument for a controller that is not it2_adaptive or t1_adaptive.
  AttitudeLoop(const control::ControllerConfig& config, double dt_control);

  /// u4, u5, u6 [N m] towards φ_ref, θ_ref, ψ_ref [rad] from the measurement.
  std::array<double, 3> compute(const control::Measurement& m, double phi_ref, double theta_ref,
                                double psi_ref);
  /// The laws' adaptation with the u4..u6 the allocator achieved, and whether each was limited.
  void adapt(const std::array<double, 3>& achieved, const std::array<bool, 3>& limited);

 private:
  std::array<std::unique_ptr<control::AdaptiveSubsystem>, 3> laws_;  // φ, θ, ψ
  control::CommandFilter phi_filter_, theta_filter_;
  bool started_ = false;
};

}  // namespace octosim::learning
