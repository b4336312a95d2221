#pragma once
/// Classical sliding mode control of one subsystem on the nominal model (docs/model.md §9):
///   s = ė + c e,  u = (−c ė − F_nom + ÿ_d − k · sw(s)) / g_nom
/// with sw(s) = sat(s/β) (boundary layer) or sign(s) (the textbook law, which chatters), and
/// F_nom, g_nom from nominal_terms(). No adaptation: what the nominal model misses (mass and
/// inertia changes, wind, drag) must be covered by k.

#include "control/controller_config.hpp"
#include "control/subsystem_law.hpp"

namespace octosim::control {

class SmcSubsystem final : public SubsystemLaw {
 public:
  /// @throws std::invalid_argument on c ≤ 0, k < 0 or β ≤ 0 (β only matters for sat).
  SmcSubsystem(Axis axis, const SmcAxisConfig& config, Switching switching, const Prior& prior);

  /// Needs in.measurement.
  SubsystemOutput compute(const SubsystemInput& in) override;
  /// The last step: e, ė, s, u and the terms F_nom, g_nom, k, the switching function and k · sw.
  bool internals(SubsystemInternals& out) const override;

 private:
  Axis axis_;
  SmcAxisConfig config_;
  Switching switching_;
  Prior prior_;
  // The last step, for internals().
  double e_ = 0.0, e_dot_ = 0.0, yd_ddot_ = 0.0, sw_ = 0.0;
  SubsystemOutput last_{};
};

}  // namespace octosim::control
