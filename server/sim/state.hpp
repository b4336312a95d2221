#pragma once
/// The plant's state vector and the fixed-size types the simulation loop uses.

#include <Eigen/Core>

namespace octosim::sim {

/// x, ẋ, y, ẏ, z, ż, φ, φ̇, θ, θ̇, ψ, ψ̇ (docs/model.md §1), then the eight rotor
/// thrusts, which are integrated only with a motor lag (plant.motor_tau > 0), or in the
/// rotor-speed model with a lag (plant.rotor_tau > 0) the eight rotor speeds Ω [rad/s].
enum StateIndex : int {
  kX = 0,
  kDx,
  kY,
  kDy,
  kZ,
  kDz,
  kPhi,
  kDphi,
  kTheta,
  kDtheta,
  kPsi,
  kDpsi,
  kRigidBodyStates
};
inline constexpr int kRotors = 8;
inline constexpr int kStates = kRigidBodyStates + kRotors;

using RigidState = Eigen::Matrix<double, kRigidBodyStates, 1>;
using PlantState = Eigen::Matrix<double, kStates, 1>;
using Thrusts = Eigen::Matrix<double, kRotors, 1>;
using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;

inline constexpr const char* kStateNames[kRigidBodyStates] = {
    "x", "dx", "y", "dy", "z", "dz", "phi", "dphi", "theta", "dtheta", "psi", "dpsi"};

}  // namespace octosim::sim
