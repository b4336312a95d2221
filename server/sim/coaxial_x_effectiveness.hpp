#pragma once
/// What the coaxial X airframe can do: the mixer A of (49), u = A F, built from rotor geometry.
///
/// Four arms at 45° to body X, each with a counter-rotating coaxial pair (docs/model.md §2):
///   arm 1 rotors 1,2 front-right; arm 2 rotors 3,4 rear-right; arm 3 rotors 5,6 rear-left;
///   arm 4 rotors 7,8 front-left. Rotors 2, 3, 6, 7 spin CW seen from above, the others CCW.
/// Rows: u3 = ΣF (thrust), u4 = k(F5..F8 − F1..F4) (roll), u5 = k(F3..F6 − F1,F2,F7,F8) (pitch),
/// u6 = κ(F2+F3+F6+F7 − F1−F4−F5−F8) (yaw), with k = (√2/2) l and κ = K_d / K_p.

#include <Eigen/Core>
#include <array>

#include "sim/state.hpp"

namespace octosim::sim {

using Effectiveness = Eigen::Matrix<double, 4, kRotors>;

struct RotorGeometry {
  double x;  ///< body X of the rotor's arm tip [m]
  double y;  ///< body Y [m]
  int spin;  ///< +1 CCW seen from above (spin vector +Z), −1 CW
};

/// Positions and spins of the eight rotors for an arm length l.
std::array<RotorGeometry, kRotors> coaxial_x_geometry(double arm);

/// A of (49) for arm length l and κ = drag / lift.
Effectiveness coaxial_x_effectiveness(double arm, double kappa);

/// Ω̄ = Ω2+Ω3+Ω6+Ω7 − Ω1−Ω4−Ω5−Ω8 with Ω_j = sqrt(max(F_j, 0) / b) (§2, §8).
double residual_rotor_speed(const Thrusts& applied, double lift);

}  // namespace octosim::sim
