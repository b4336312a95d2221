#pragma once
/// The controller's nominal model of each subsystem of (47), ÿ_i = F_i + g_i u_i, built from the
/// prior (controller.prior) and the measurement, for the sliding mode baseline (§9).

#include "control/controller.hpp"
#include "control/controller_config.hpp"

namespace octosim::control {

struct NominalTerms {
  double f = 0.0;  ///< drift F_i
  double g = 1.0;  ///< input gain g_i (> 0)
};

/// F and g of (47) at the measured state, with the prior's mass and inertias:
///   x, y:  F = 0,              g = u3 / m
///   z:     F = −g_grav,        g = cos φ cos θ / m
///   φ:     F = a4 θ̇ ψ̇,        g = 1/Ix,   a4 = (Iy − Iz)/Ix
///   θ:     F = a7 φ̇ ψ̇,        g = 1/Iy,   a7 = (Iz − Ix)/Iy
///   ψ:     F = a10 φ̇ θ̇,       g = 1/Iz,   a10 = (Ix − Iy)/Iz
/// Neglected, and left to the switching term: the drag terms a1 ẋ, a2 ẏ, a3 ż, a5 φ̇², a8 θ̇²,
/// a11 ψ̇² (the prior carries no drag coefficients, and they are ~1e-3 of the rest near hover) and
/// the gyroscopic terms a6 Ω̄ θ̇, a9 Ω̄ φ̇ (the controller does not measure rotor speeds;
/// J_H/Ix ≈ 7e-4). The gains are kept away from 0: u3 ≥ 0.1 m g for x, y (on the ground, before
/// take-off) and cos φ cos θ ≥ 0.5 for z (the vehicle knocked far over).
NominalTerms nominal_terms(Axis axis, const Measurement& m, double u3, const Prior& prior);

}  // namespace octosim::control
