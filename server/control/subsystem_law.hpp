#pragma once
/// The control law of one subsystem of (47), ÿ_i = F_i + g_i u_i + Δ_i, as the cascade
/// (CascadeController) drives it: tracking errors in, u_i out, then the applied u_i back.

#include "control/controller.hpp"

namespace octosim::control {

/// What a subsystem's law sees at one control step.
struct SubsystemInput {
  double y = 0.0;        ///< measured state of the subsystem (first FLS input)
  double y_dot = 0.0;    ///< its rate (second FLS input)
  double e = 0.0;        ///< y − y_d (wrapped to (−π, π] for ψ)
  double e_dot = 0.0;    ///< ẏ − ẏ_d
  double yd_ddot = 0.0;  ///< ÿ_d
  /// Context for laws built on the nominal model (47): the whole measurement, and this step's
  /// thrust command u3 (for x and y, whose g is u3/m). Adaptive laws ignore both.
  const Measurement* measurement = nullptr;
  double u3 = 0.0;
};

/// The cascade's tracking input of subsystem a towards the desired pos_d, vel_d, acc_d (ψ's e is
/// the caller's to wrap).
inline SubsystemInput tracking_input(Axis a, const Measurement& m, double pos_d, double vel_d, double acc_d) {
  SubsystemInput in;
  in.y = m.pos(a);
  in.y_dot = m.rate(a);
  in.e = in.y - pos_d;
  in.e_dot = in.y_dot - vel_d;
  in.yd_ddot = acc_d;
  in.measurement = &m;
  return in;
}

/// What it commands, with the terms behind the command for telemetry.
struct SubsystemOutput {
  double u = 0.0;      ///< the subsystem's control (u1 … u6)
  double s = 0.0;      ///< sliding surface ė + c e, (31)
  double f_hat = 0.0;  ///< drift estimate F̂ (or the nominal F)
  double g_hat = 0.0;  ///< gain estimate ĝ (or the nominal g)
  /// The type-reduced ends behind F̂ and ĝ, (24)-(27): y_l with θ_L, y_r with θ_R (adaptive laws
  /// only; equal for a type-1 law).
  double f_yl = 0.0, f_yr = 0.0, g_yl = 0.0, g_yr = 0.0;
};

class SubsystemLaw {
 public:
  virtual ~SubsystemLaw() = default;
  /// The control for this step. Must not allocate.
  virtual SubsystemOutput compute(const SubsystemInput& in) = 0;
  /// Runs the adaptation for the step just computed with the control actually applied;
  /// `limited` is true while a clamp or a rotor saturation limited this subsystem (§7).
  virtual void adapt(double /*u_applied*/, bool /*limited*/) {}
  /// True when SubsystemOutput::f_hat / g_hat are adaptive estimates.
  virtual bool has_estimates() const { return false; }
  /// This law's insides at its last step (Controller::internals): false if it has none.
  virtual bool internals(SubsystemInternals& /*out*/) const { return false; }
};

}  // namespace octosim::control
