#pragma once
/// The rotor-speed model (`plant.rotor_model = speed`, docs/model.md §3): what a brushless motor
/// and its propeller do with a thrust command.
///
///   Ω_c = clamp(√(max(F_c, 0) / b), Ω_min, Ω_max)        the ESC's speed command
///   dΩ/dt = clamp((Ω_c − Ω) / τ, −Ω̇_max, Ω̇_max)        the motor's lag and its rate limit
///   F = b Ω²                                             the thrust it gives
///
/// b is the plant's lift coefficient K_p: the command is mapped with the same b the rotor
/// produces with, as a flight controller's calibrated thrust curve does. With τ = 0 the speed is
/// the command at once (and Ω̇_max must be 0: validated at parse time).

#include "sim/plant_params.hpp"
#include "sim/state.hpp"

namespace octosim::sim {

/// Ω_c of each rotor [rad/s] for the commanded thrusts [N].
Thrusts speed_command(const Thrusts& commanded, const PlantParams& p);

/// dΩ/dt of each rotor [rad/s²] at speeds `omega` under the command `omega_c` (rotor_tau > 0).
Thrusts speed_derivative(const Thrusts& omega, const Thrusts& omega_c, const PlantParams& p);

/// b Ω² of each rotor [N].
Thrusts speed_thrust(const Thrusts& omega, const PlantParams& p);

/// The most thrust a rotor gives [N]: thrust_max, or b Ω_max² when the speed model's Ω_max caps
/// it lower (what the judge's feasibility counts on).
double rotor_thrust_limit(const PlantParams& p);

/// The speed each rotor needs for `thrust` [N] (no clamp): the hover equilibrium's.
double speed_for_thrust(double thrust, const PlantParams& p);

}  // namespace octosim::sim
