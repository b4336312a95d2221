#pragma once
/// How u3..u6 are turned into eight rotor thrusts within [0, thrust_max].
///
/// First the minimum-norm solution F = Aᵀ(AAᵀ)⁻¹u on the rotors the allocator believes work
/// (A's columns scaled by the known effectiveness λ̂_j and the air's prior; a lost rotor is pinned to 0). With
/// a known fault the norm is weighted, F = W⁻¹Aᵀ(AW⁻¹Aᵀ)⁻¹u, with the faulty rotor's coaxial partner made
/// cheap, so it takes over most of the lost share. If that solution is within the limits it is returned as
/// is, so A·F = u exactly. Otherwise the box problem is solved with the priorities as a sequence
/// (sim/allocation_lexicographic.hpp): roll and pitch as close to the demand as the rotors allow, then thrust
/// with those held, then yaw, then the smallest weighted norm with all four held, as PX4's mixer orders them.
/// A demand the rotors can meet is met exactly (every stage's error is then zero); one they cannot is paid
/// for in yaw first, then thrust, and in roll and pitch last. We chose an exact active-set solve per stage
/// over a redistributed pseudo-inverse because redistribution can stop short of a feasible point, and over
/// one QP with priority weights because weights large enough to order the rows round the lower rows'
/// exactness away; with eight variables a stage takes a handful of steps.

#include <array>

#include "sim/coaxial_x_effectiveness.hpp"
#include "sim/state.hpp"

namespace octosim::sim {

struct AllocationResult {
  Thrusts thrust = Thrusts::Zero();  ///< commanded rotor thrusts [N]
  Vec4 achieved = Vec4::Zero();      ///< A_known · F: what the allocator believes it produces
  bool saturated = false;            ///< a limit was active
  std::array<bool, 4> limited{};     ///< per u3..u6: achieved differs from the demand
  bool demand_unmet() const { return limited[0] || limited[1] || limited[2] || limited[3]; }
};

class ThrustAllocator {
 public:
  ThrustAllocator(const Effectiveness& a, double thrust_max);

  /// The effectiveness the allocator believes rotor j has (a fault known to it): scales rotor j's
  /// column and makes its coaxial partner cheaper in the weighted norm.
  void set_known_effectiveness(int rotor_index, double lambda);
  /// What the air is known to leave of each rotor's thrust (the coaxial prior): scales the columns
  /// of A alone, on top of any known fault, and leaves the norm's weights to the faults.
  void set_effectiveness_prior(const Thrusts& prior);
  void set_thrust_max(double thrust_max) { thrust_max_ = thrust_max; }

  /// u = (u3, u4, u5, u6). Does not allocate.
  AllocationResult allocate(const Vec4& u) const;

  const Effectiveness& effectiveness() const { return a_; }
  /// A of (49) before any λ̂ scaling, and the λ̂ it is scaled by (what a fault detector predicts with).
  const Effectiveness& nominal_effectiveness() const { return a_nominal_; }
  /// The known faults' λ̂ (1: no fault known), without the prior.
  const Thrusts& known_effectiveness() const { return lambda_; }
  const Thrusts& effectiveness_prior() const { return prior_; }
  /// prior ⊙ λ̂: the columns' scale in effectiveness() (what a fault detector predicts with).
  Thrusts believed_effectiveness() const { return prior_.cwiseProduct(lambda_); }

 private:
  void refresh();

  Effectiveness a_nominal_;
  Effectiveness a_;  // columns scaled by prior ⊙ λ̂
  Thrusts lambda_ = Thrusts::Ones();
  Thrusts prior_ = Thrusts::Ones();
  Thrusts weight_ = Thrusts::Ones();  // weighted minimum-norm costs
  Eigen::Matrix<double, kRotors, 4> pinv_;
  Thrusts sqrt_weight_ = Thrusts::Ones();  // x = √w·F: the weighted norm in plain coordinates
  Vec4 row_scale_ = Vec4::Ones();          // 1 / ‖row i of A‖
  Effectiveness a_stages_;                 // diag(row_scale) · A · diag(1/√w)
  double thrust_max_;
};

}  // namespace octosim::sim
