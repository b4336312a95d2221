#pragma once
/// Cascaded PID baseline (docs/model.md §9): position PID with gravity feed-forward gives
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
  /// The last step of one channel: e, ė, u (the axis's u1..u6) and the terms p = −kp e,
  /// i = −ki ∫e, d = −kd ė, the feed-forward and the commanded acceleration they sum to.
  bool internals(Axis axis, SubsystemInternals& out) const override;

 private:
  /// One PID channel on error e = y − y_d; returns the commanded acceleration.
  double channel(Axis a, double e, double e_dot, double feed_forward);

  PidConfig gains_;
  Prior prior_;
  double tilt_max_;
  double dt_;
  std::array<double, kAxes> integral_{};
  CommandFilter phi_filter_, theta_filter_;
  // The last step, for internals().
  struct Channel {
    double e = 0.0, e_dot = 0.0, feed_forward = 0.0, accel = 0.0;
  };
  std::array<Channel, kAxes> last_{};
  std::array<double, 6> last_u_{};
};

}  // namespace octosim::control
