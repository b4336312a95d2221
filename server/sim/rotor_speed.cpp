#include "sim/rotor_speed.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace octosim::sim {

double speed_for_thrust(double thrust, const PlantParams& p) {
  return std::sqrt(std::max(thrust, 0.0) / p.lift);
}

double rotor_thrust_limit(const PlantParams& p) {
  if (p.rotor_model != RotorModel::speed || !(p.omega_max > 0.0)) return p.thrust_max;
  return std::min(p.thrust_max, p.lift * p.omega_max * p.omega_max);
}

Thrusts speed_command(const Thrusts& commanded, const PlantParams& p) {
  const double hi = p.omega_max > 0.0 ? p.omega_max : std::numeric_limits<double>::infinity();
  Thrusts w;
  for (int j = 0; j < kRotors; ++j) w[j] = std::clamp(speed_for_thrust(commanded[j], p), p.omega_min, hi);
  return w;
}

Thrusts speed_derivative(const Thrusts& omega, const Thrusts& omega_c, const PlantParams& p) {
  const Thrusts d = (omega_c - omega) / p.rotor_tau;
  if (!(p.omega_rate_max > 0.0)) return d;
  return d.cwiseMax(-p.omega_rate_max).cwiseMin(p.omega_rate_max);
}

Thrusts speed_thrust(const Thrusts& omega, const PlantParams& p) {
  return p.lift * omega.cwiseAbs2();
}

}  // namespace octosim::sim
