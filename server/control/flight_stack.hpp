#pragma once
/// A Controller decorator: the flight stack a real vehicle runs between its state estimate and
/// its control law (docs/model.md §11). Each control step it filters the measured rates (notch,
/// then the gyro low-pass, then the D-term low-pass on φ̇, θ̇, ψ̇, and a yaw low-pass on ψ̇; a low-pass on ẋ, ẏ,
/// ż) and hands the filtered measurement to the law it wraps; the angles and positions pass as they are.
/// With `disturbance_cutoff` it also runs a translational disturbance observer (docs/model.md §11,
/// after incremental nonlinear dynamic inversion: E. Smeur, G. de Croon, Q. Chu, "Cascaded
/// incremental nonlinear dynamic inversion for MAV disturbance rejection", Control Engineering
/// Practice 73, 2018): the specific force the measured velocities show over the last step, less
/// what the thrust explains at that step's attitude, low-passed,
///     d̂ = LPF( f − (f·b₃) b₃ )  horizontally,   d̂_z = LPF( f_z − (T/m̂) cos φ cos θ ),
/// with f = Δv/Δt + g e_z, b₃ the body's z axis, T the thrust the allocator achieved and m̂ the
/// prior mass, and asks the x, y and z laws for the reference's acceleration less d̂. Everything
/// else (adaptation, estimates, internals) is the wrapped law's.

#include <array>
#include <memory>

#include "control/biquad.hpp"
#include "control/controller.hpp"
#include "control/controller_config.hpp"

namespace octosim::control {

class FlightStack final : public Controller {
 public:
  /// @throws std::invalid_argument on a missing law, a non-positive dt, or a cutoff or notch
  /// centre (when not 0) outside (0, Nyquist) of the control rate.
  /// `prior` is the controller's own (its mass and g are the observer's model of the thrust).
  FlightStack(std::unique_ptr<Controller> law, const FlightStackConfig& config, double dt_control,
              const Prior& prior);

  ControlOutput compute(double t, const Measurement& m, const Reference& r) override;
  void adapt(const AllocationFeedback& feedback) override;
  bool has_estimates() const override { return law_->has_estimates(); }
  bool internals(Axis axis, SubsystemInternals& out) const override { return law_->internals(axis, out); }

  /// The measurement the law saw at the last step.
  const Measurement& filtered() const { return filtered_; }

 private:
  struct Chain {  // the filters of one rate, in the order they run
    std::array<Biquad, 4> stages;
    int n = 0;
    void reset(double x);
    double apply(double x);
  };
  void observe(const Measurement& m);

  std::unique_ptr<Controller> law_;
  std::array<Chain, kAxes> chains_;  // per axis, on the rate v[2 i + 1]
  bool started_ = false;
  Measurement filtered_;
  // The disturbance observer: on when its cutoff is not 0.
  bool observer_ = false;
  double dt_ = 0.0, mass_ = 1.0, g_ = 9.81, limit_ = 0.0;
  std::array<Biquad, 3> dist_filter_{};
  std::array<double, 3> dist_{};  // its estimate [m/s²]
  Measurement last_{};            // the measurement of the previous step
  double last_thrust_ = 0.0;      // u3 achieved at the previous step [N]
  bool have_last_ = false, have_thrust_ = false;
};

/// Wraps `law` in a FlightStack when config.enabled, else returns it unchanged.
std::unique_ptr<Controller> with_flight_stack(std::unique_ptr<Controller> law,
                                              const FlightStackConfig& config, double dt_control,
                                              const Prior& prior);

/// The law's config as the stack flies it: every hitting term's width β scaled by
/// boundary_scale, and smc's sign(s) replaced by sat(s/Φ). Unchanged when the stack is off.
/// @throws std::invalid_argument on a boundary_scale that is not positive and finite.
ControllerConfig with_boundary_layer(const ControllerConfig& config);

}  // namespace octosim::control
