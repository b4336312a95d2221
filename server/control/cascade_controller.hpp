#pragma once
/// The cascade of the paper's Section 5.2 (Fig. 6), around six SubsystemLaws
/// (docs/model.md §7):
///   z → u3;  x, y → the virtual inputs u1, u2 (g = u3/m);
///   (u1, u2) → tilt limit and exact inversion at the measured ψ → (φ_d, θ_d) (invert_tilt;
///   the paper's (76), (82) are its small-angle form) → second-order command filters, which also
///   give φ̇_d, φ̈_d, θ̇_d, θ̈_d;  φ, θ, ψ → u4, u5, u6, with the ψ error wrapped to (−π, π].
/// adapt() hands each law the control actually applied: the allocator's achieved u3..u6, and for
/// x, y the (u1, u2) left after the tilt limit; x and y count as limited while that limit acts.

#include <array>
#include <memory>

#include "control/attitude_command.hpp"
#include "control/controller.hpp"
#include "control/controller_config.hpp"
#include "control/subsystem_law.hpp"

namespace octosim::control {

class CascadeController final : public Controller {
 public:
  using Laws = std::array<std::unique_ptr<SubsystemLaw>, kAxes>;

  /// @throws std::invalid_argument on a missing law, tilt_max outside (0, π/2), or an invalid
  /// command filter (ω_n ≤ 0, ζ ≤ 0) or dt ≤ 0.
  CascadeController(Laws laws, double tilt_max, const CommandFilterConfig& filter, double dt_control);

  ControlOutput compute(double t, const Measurement& m, const Reference& r) override;
  void adapt(const AllocationFeedback& feedback) override;
  bool has_estimates() const override { return laws_[0]->has_estimates(); }
  bool internals(Axis axis, SubsystemInternals& out) const override;

  const SubsystemLaw& law(Axis a) const { return *laws_[idx(a)]; }

 private:
  Laws laws_;
  double tilt_max_;
  CommandFilter phi_filter_, theta_filter_;
  bool started_ = false;
  TiltCommand tilt_;  // of the last compute(), for adapt()
};

}  // namespace octosim::control
