#pragma once
/// From the position loops' virtual inputs to desired roll and pitch (docs/model.md §7).

namespace octosim::control {

struct TiltCommand {
  double u1 = 0.0;  ///< after the tilt limit
  double u2 = 0.0;
  double phi_d = 0.0;
  double theta_d = 0.0;
  bool clamped = false;  ///< true when the tilt limit scaled (u1, u2) down
};

/// Scales (u1, u2) so that sqrt(u1^2 + u2^2) <= sin(tilt_max) (controller.tilt_max), then
/// inverts u1 = cφ sθ cψ + sφ sψ, u2 = cφ sθ sψ − sφ cψ exactly at the measured ψ:
/// φ_d = asin(u1 sψ − u2 cψ), θ_d = asin((u1 cψ + u2 sψ) / cos φ_d). The paper's (76), (82)
/// are the small-angle version of this.
TiltCommand invert_tilt(double u1, double u2, double psi, double tilt_max);

/// Second-order command filter (controller.command_filter): ẍ = ωn²(r − x) − 2ζωn ẋ, integrated
/// exactly enough at the control rate (semi-implicit Euler sub-steps) to supply the attitude
/// loops with a smooth desired angle and its first two derivatives.
class CommandFilter {
 public:
  CommandFilter(double wn, double zeta, double dt);
  void reset(double value);
  /// Advances one control step towards r; returns nothing, read value()/rate()/accel().
  void update(double r);
  double value() const { return x_; }
  double rate() const { return v_; }
  double accel() const { return a_; }

 private:
  double wn_, zeta_, dt_;
  int substeps_;
  double x_ = 0.0, v_ = 0.0, a_ = 0.0;
};

/// Wraps an angle to (−π, π].
double wrap_pi(double a);

}  // namespace octosim::control
