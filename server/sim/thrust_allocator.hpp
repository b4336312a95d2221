#pragma once
/// How u3..u6 are turned into eight rotor thrusts within [0, thrust_max].
///
/// First the minimum-norm solution F = Aᵀ(AAᵀ)⁻¹u on the rotors the allocator believes work
/// (A's columns scaled by the known effectiveness λ̂_j; a lost rotor is pinned to 0). With a
/// known fault the norm is weighted, F = W⁻¹Aᵀ(AW⁻¹Aᵀ)⁻¹u, with the faulty rotor's coaxial
/// partner made cheap, so it takes over most of the lost share. If that
/// solution is within the limits it is returned as is, so A·F = u exactly. Otherwise a small
/// box-constrained weighted least-squares problem is solved exactly by an active-set method:
///   min ‖W(A F − u)‖² + ε‖F‖²  subject to 0 ≤ F ≤ thrust_max,
/// with A's rows scaled to unit norm and W = diag(w, w, w, 1): thrust, roll and pitch weigh
/// w = 1e3 times more than yaw, so a demand the rotors cannot meet is paid for in yaw first.
/// With that active set fixed, an exact minimum-norm solution on the free rotors replaces the
/// QP's when one exists, so a demand the rotors can meet is met exactly. We chose the QP over a redistributed
/// pseudo-inverse because redistribution has no priority order and can stop short of a
/// feasible point; with eight variables the active set converges in a handful of 8×8 solves.

#include <array>

#include "sim/coaxial_x_effectiveness.hpp"
#include "sim/state.hpp"

namespace octosim::sim {

struct AllocationResult {
  Thrusts thrust = Thrusts::Zero();  ///< commanded rotor thrusts [N]
  Vec4 achieved = Vec4::Zero();      ///< A_known · F: what the allocator believes it produces
  bool saturated = false;            ///< a limit was active
  std::array<bool, 4> limited{};     ///< per u3..u6: achieved differs from the demand
};

class ThrustAllocator {
 public:
  ThrustAllocator(const Effectiveness& a, double thrust_max);

  /// The effectiveness the allocator believes rotor j has (a fault known to it).
  void set_known_effectiveness(int rotor_index, double lambda);
  void set_thrust_max(double thrust_max) { thrust_max_ = thrust_max; }

  /// u = (u3, u4, u5, u6). Does not allocate.
  AllocationResult allocate(const Vec4& u) const;

  const Effectiveness& effectiveness() const { return a_; }
  /// A of (49) before any λ̂ scaling, and the λ̂ it is scaled by (what a fault detector predicts with).
  const Effectiveness& nominal_effectiveness() const { return a_nominal_; }
  const Thrusts& known_effectiveness() const { return lambda_; }

 private:
  void refresh();
  void polish(const Vec4& u, const std::array<int, kRotors>& state, const Thrusts& lo, const Thrusts& hi,
              Thrusts& f) const;

  Effectiveness a_nominal_;
  Effectiveness a_;  // columns scaled by λ̂
  Thrusts lambda_ = Thrusts::Ones();
  Thrusts weight_ = Thrusts::Ones();  // weighted minimum-norm costs
  Eigen::Matrix<double, kRotors, 4> pinv_;
  double thrust_max_;
};

}  // namespace octosim::sim
