#pragma once
/// Cascaded PID baseline (MODEL_AND_CONTROL.md §9): position PID with gravity feed-forward gives
/// the accelerations a_x, a_y, a_z; u3 = m (g + a_z) / (cφ cθ) and (u1, u2) = m (a_x, a_y) / u3
/// are inverted exactly to φ_d, θ_d (§7); attitude PID gives angular accelerations, times the
/// prior inertias, as u4, u5, u6. Uses only the measurement, the reference and the prior.

#include <array>

#include "control/attitude_command.hpp"
#include "control/controller.hpp"
#include "control/controller_config.hpp"

namespace octosim::control {

class PidController final : public Controller {
 public:
  PidController(const ControllerConfig& config, double dt_control);
  ControlOutput compute(double t, const Measurement& m, const Reference& r) override;

 private:
  /// One PID channel on error e = y − y_d; returns the commanded acceleration.
  double channel(Axis a, double e, double e_dot, double feed_forward);

  PidConfig gains_;
  Prior prior_;
  double tilt_max_;
  double dt_;
  std::array<double, kAxes> integral_{};
  CommandFilter phi_filter_, theta_filter_;
};

}  // namespace octosim::control
