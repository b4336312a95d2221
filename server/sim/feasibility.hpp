#pragma once
/// Can the rotors hold the reference? The judge's question (sim/flight_verdict.hpp), answered with
/// the true plant: its mass, inertias, effectiveness A of (49), each rotor's true effectiveness λ_j
/// and the thrust limit. Nothing here is known to the controller.
///
/// The rotors give the wrenches u = A diag(λ) F with F in [0, thrust_max]⁸: a zonotope Z. The
/// capacity along a needed wrench w is α* = max{α ≥ 0 : α w ∈ Z}; w is feasible iff α* ≥ 1. By LP
/// duality α* = min over d with w·d = 1 of h(d) = Σ_j λ_j thrust_max max(0, a_j·d), Z's support
/// function, a convex piecewise-linear function whose minimum is at a vertex of the arrangement
/// of the planes a_j·d = 0: each vertex is the normal n of three of them, scaled to w·d = 1. The
/// normals depend only on A and which rotors work, so they are computed once per fault and a
/// check is 8 choose 3 = 56 dot products, cheap enough for every control step.

#include <limits>
#include <vector>

#include "sim/coaxial_x_effectiveness.hpp"
#include "sim/octorotor_plant.hpp"
#include "sim/plant_params.hpp"
#include "sim/state.hpp"

namespace octosim::sim {

/// The wrench (u3 thrust [N], u4, u5, u6 torques [N m]) that holds the reference at rest in
/// attitude: thrust m |a_ref + g e_z − w_acc| + drag at the reference velocity (the body tilts
/// to align it), torques I (ψ̈_ref e_z − d) against the torque disturbance d; wind and gusts
/// as the plant sees them at that instant (sim/octorotor_plant.cpp (47)).
Vec4 needed_wrench(const PlantParams& p, const Vec3& ref_vel, const Vec3& ref_acc, double yaw_acc,
                   const DisturbanceSample& d);

struct Feasibility {
  double capacity = 0.0;  ///< α*: the rotors give at most α* × the needed wrench (∞ for w = 0)
  double needed = 0.0;    ///< its thrust w[0] [N]
  /// Thrust margin along w [N]: (α* − 1) w[0], negative when infeasible (40 kg on eight 6 N
  /// rotors: 48 − 392.4 = −344.4 N).
  /// With nothing needed (w = 0, α* = ∞) the margin is unbounded, not ∞ × 0.
  double margin() const {
    return capacity == std::numeric_limits<double>::infinity() ? capacity : (capacity - 1.0) * needed;
  }
  bool feasible() const { return capacity >= 1.0; }
};

/// α* of the zonotope of A diag(λ) [0, thrust_max]⁸, its vertex normals precomputed.
class WrenchCapacity {
 public:
  WrenchCapacity(const Effectiveness& a, double thrust_max);
  /// The true effectiveness of every rotor (recomputes the normals only when which work changes).
  void set_lambda(const Thrusts& lambda);
  /// The rotors' thrust limit in force (a battery's sag lowers it, at every step): the same
  /// normals and supports, α* ∝ it, so it costs nothing to change.
  void set_thrust_max(double thrust_max);
  Feasibility check(const Vec4& w) const;

 private:
  struct Vertex {
    Vec4 n;           // unit normal of three planes a_j·d = 0 (or of null directions)
    double up, down;  // h(n), h(−n) at support_limit_
  };
  void rebuild();
  Effectiveness a_;
  double thrust_max_;
  double support_limit_;  // the thrust limit up and down are computed at (the constructor's)
  Thrusts lambda_ = Thrusts::Ones();
  std::vector<Vertex> vertices_;
  std::vector<Vec4> null_;  // directions no working rotor acts along (rank A diag(λ) < 4)
};

/// The wrenches the plant's rotors give under the coaxial interference at equal commands within each
/// pair (sim/coaxial_pair.hpp): the thrust rows of A with column j scaled by rotor j's thrust factor,
/// the yaw row as it is (torque factor 1). Exact for equal commands within a pair; where a pair's
/// commands differ, its more loaded rotor's factor is higher (a rotor alone is free), so the
/// capacity it gives is the one the judge can count on [choice].
Effectiveness air_effectiveness(const Effectiveness& a, const Thrusts& thrust_factor);

/// One-shot form of WrenchCapacity: α* and the margin of w.
Feasibility check_wrench(const Effectiveness& a, const Thrusts& lambda, double thrust_max, const Vec4& w);

}  // namespace octosim::sim
