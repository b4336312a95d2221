#pragma once
/// The energy-aware allocation (`power.split = min_power`): of all the thrusts that give the
/// wrench the allocator's answer gives, the one the rotors give for the least power.
///
/// The allocation A F = u leaves a 4-dimensional null space (A is 4 × 8): within each coaxial
/// pair thrust can move between the upper and the lower rotor, and between pairs, without changing
/// u3..u6. Momentum theory (sim/rotor_power.hpp) prices rotor j at κ_j F_j^{3/2}, κ_j its
/// induced-power factor (a lower rotor in the upper one's wake pays more). The problem
///   min Σ_j κ_j F_j^{3/2}  subject to  A F = A F_alloc,  0 ≤ F_j ≤ hi_j
/// is convex and separable, so it is solved in its 4 dual variables y: stationarity gives
/// F_j(y) = clip(((a_jᵀ y)⁺ / (1.5 κ_j))², 0, hi_j), and Newton's method on the concave dual (a 4 × 4
/// solve per iteration, with a backtracking line search) finds the y with A F(y) = A F_alloc.
/// The allocator's own answer is kept when the iteration does not converge (it never has in
/// the tests) or would cost more, so the wrench the controller asked for is never changed.
/// With every κ_j equal and no limit active the answer is the allocator's minimum-norm one only
/// when F_alloc is uniform (a hover); in manoeuvres it differs, by little. This is the split of
/// isolated rotors, whose thrust is their command; with the coaxial interference on the thrust
/// is not the command, and min_power_split_coaxial below solves the problem in command space.

#include "sim/coaxial_pair.hpp"
#include "sim/coaxial_x_effectiveness.hpp"
#include "sim/state.hpp"

namespace octosim::sim {

struct SplitResult {
  Thrusts thrust = Thrusts::Zero();  ///< the least-power thrusts [N]
  int iterations = 0;                ///< Newton iterations taken
  bool converged = false;            ///< false: `thrust` is the allocator's, unchanged
};

/// `a`: the allocator's effectiveness (columns of rotors it believes lost are zero and those
/// rotors get 0); `kappa`: the induced-power factors; `thrust_max`: the upper limit. Does not
/// allocate.
SplitResult min_power_split(const Effectiveness& a, const Thrusts& allocated, const Thrusts& kappa,
                            double thrust_max);

/// Σ_j κ_j max(F_j, 0)^{3/2}: what the split minimises (power up to the factor of rotor_power.hpp).
double split_cost(const Thrusts& f, const Thrusts& kappa);

/// κ_j of the eight rotors at thrusts `t`, arm by arm (sim/coaxial_pair.hpp: rotors 2k−1 upper,
/// 2k lower). Does not allocate.
Thrusts coaxial_kappa(const Thrusts& t, const CoaxialPairParams& p);

/// The thrusts the commands F give with the coaxial interference (as the plant's rotors do, no
/// fault): each F_j times its pair's thrust factor at the pair's commands. Does not allocate.
Thrusts coaxial_thrusts(const Thrusts& command, const CoaxialPairParams& p);

/// What commands F give with the coaxial interference (as the plant's rotors do, no fault): the
/// thrust rows of `a` on the thrusts F_j · (thrust factor of its pair), the yaw row on F (torque
/// factor 1). Does not allocate.
Vec4 coaxial_wrench(const Effectiveness& a, const Thrusts& command, const CoaxialPairParams& p);

/// The commands that give each pair the thrusts `thrust` (the inverse of the closure, in closed
/// form). Does not allocate.
Thrusts coaxial_commands(const Thrusts& thrust, const CoaxialPairParams& p);

/// The split under the coaxial interference, in command space. A rotor's thrust is its command
/// times a factor of its pair's command ratio, and (the closure of sim/coaxial_pair.hpp) a
/// command F takes the induced power of an isolated rotor at F, so the pairs' power is
/// Σ_j F_j^{3/2} (times rotor_power's coefficient) whatever the split. Each pair's thrust
/// P_k = T_u + T_l, which the upper and lower rotors give at one point, holds u3..u5; the yaw
/// u6 = Σ_k b_k (F_u − F_l) couples the pairs. With σ_k = T_l / P_k each pair's commands are closed
/// forms, F = P_k f(σ_k), so the split is
///   min Σ_k P_k^{3/2} φ(σ_k)  s.t.  Σ_k b_k P_k ψ(σ_k) = u6,
/// φ = f_u^{3/2} + f_l^{3/2}, ψ = f_u − f_l: Newton's method on its Lagrangian (the Hessian is
/// diagonal in σ, bordered by the one constraint: a closed-form solve), from the allocator's
/// split, derivatives exact (forward-mode second-order jets). The pairs' thrusts and u6 are held
/// to round-off: the plant produces the wrench the allocator's commands would have produced.
/// Held as the allocator gives them: a pair with a rotor known faulty (`known_lambda` < 1) or
/// commanded 0. The allocator's commands are kept (converged false) when the iteration does not
/// converge, a command would leave [0, thrust_max] or the power would not fall. `a`: the mixer
/// before any known effectiveness. Does not allocate.
SplitResult min_power_split_coaxial(const Effectiveness& a, const Thrusts& known_lambda,
                                    const Thrusts& allocated, const CoaxialPairParams& p, double thrust_max);

}  // namespace octosim::sim
