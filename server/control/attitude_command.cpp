#include "control/attitude_command.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace octosim::control {

TiltCommand invert_tilt(double u1, double u2, double psi, double tilt_max) {
  TiltCommand out;
  const double limit = std::sin(tilt_max);
  const double norm = std::sqrt(u1 * u1 + u2 * u2);  // accelerations: no overflow to guard against
  if (norm > limit) {
    const double scale = limit / norm;
    u1 *= scale;
    u2 *= scale;
    out.clamped = true;
  }
  out.u1 = u1;
  out.u2 = u2;
  const double sp = std::sin(psi), cp = std::cos(psi);
  const double sphi = std::clamp(u1 * sp - u2 * cp, -1.0, 1.0);
  out.phi_d = std::asin(sphi);
  const double cphi = std::cos(out.phi_d);
  out.theta_d = std::asin(std::clamp((u1 * cp + u2 * sp) / cphi, -1.0, 1.0));
  return out;
}

CommandFilter::CommandFilter(double wn, double zeta, double dt) : wn_(wn), zeta_(zeta), dt_(dt) {
  // Keep each sub-step well inside the stability region of semi-implicit Euler (ωn·h ≤ 0.05).
  substeps_ = std::max(1, static_cast<int>(std::ceil(wn * dt / 0.05)));
}

void CommandFilter::reset(double value) {
  x_ = value;
  v_ = 0.0;
  a_ = 0.0;
}

void CommandFilter::update(double r) {
  const double h = dt_ / substeps_;
  for (int i = 0; i < substeps_; ++i) {
    a_ = wn_ * wn_ * (r - x_) - 2.0 * zeta_ * wn_ * v_;
    v_ += h * a_;
    x_ += h * v_;
  }
  a_ = wn_ * wn_ * (r - x_) - 2.0 * zeta_ * wn_ * v_;
}

double wrap_pi(double a) {
  constexpr double kPi = std::numbers::pi;
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0.0) a += 2.0 * kPi;
  return a - kPi;
}

}  // namespace octosim::control
