#pragma once
/// The vector RK4 step of sim/plant_batch.cpp, written once with GCC vector extensions and
/// instantiated per width inside functions built for that width's instructions. Lane i of every
/// vector is vehicle i of a group; each line below is the scalar line of OctorotorPlant it
/// mirrors, with the same operations in the same order (see plant_batch.hpp for why).

#include <cmath>
#include <cstring>

#include "sim/state.hpp"

#pragma GCC diagnostic push
// The vectors never cross a call that is not inlined, so the ABI GCC warns about (how a wide
// vector is passed without AVX) is never used.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace octosim::sim::batch {

inline constexpr int kMaxLanes = 8;

/// Per-lane parameters as PlantParams holds them; the kernel derives the rest once per step,
/// exactly as OctorotorPlant::derivative derives them.
enum Param : int {
  kK1,
  kK2,
  kK3,
  kK4,
  kK5,
  kK6,
  kMass,
  kGravity,
  kIx,
  kIy,
  kIz,
  kRotorInertia,
  kGyro,  // 1 under gyroscopic = paper, −1 under physical
  kLift,
  kMotorTau,    // 1 without a lag (unused then)
  kSignedDrag,  // 1 under rotational_drag = signed, else 0
  kArmK,        // k = (√2/2) l of the mixer (49): A's roll and pitch entries are ±k
  kKappa,       // κ = K_d / K_p: A's yaw entries are ±κ
  kParams
};
/// One disturbance sample: W, the gust, the torque d, and 1 where W is a force.
inline constexpr int kSampleValues = 10;
inline constexpr int kSamples = 3;  // at t, t + h/2, the left limit at t + h

/// A group's inputs and outputs, one row of kMaxLanes lanes per quantity.
enum Row : int {
  kRowState = 0,
  kRowCommanded = kRowState + kStates,
  kRowLambda = kRowCommanded + kRotors,
  kRowParam = kRowLambda + kRotors,
  kRowSample = kRowParam + kParams,  // sample k's value v at k * kSampleValues + v
  kRows = kRowSample + kSamples * kSampleValues
};

struct Group {
  alignas(64) double v[kRows][kMaxLanes];
  int filled = 0;    // lanes holding a vehicle; the others copy lane 0 (no libm calls for them)
  bool lag = false;  // every lane's rotor thrusts are states (motor_tau > 0)
};

using D2 = double __attribute__((vector_size(16)));
using D4 = double __attribute__((vector_size(32)));
using D8 = double __attribute__((vector_size(64)));
template <class V>
using Int = decltype(V{} < V{});
template <class V>
inline constexpr int kLanes = sizeof(V) / sizeof(double);

#define OCTOSIM_BATCH_INLINE [[gnu::always_inline]] inline

template <class V>
OCTOSIM_BATCH_INLINE V load(const double* p) {
  V v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <class V>
OCTOSIM_BATCH_INLINE void store(double* p, const V& v) {
  std::memcpy(p, &v, sizeof v);
}
/// x in every lane (not V{} + x, which turns −0 into +0).
template <class V>
OCTOSIM_BATCH_INLINE V splat(double x) {
  V v;
  for (int i = 0; i < kLanes<V>; ++i) v[i] = x;
  return v;
}
/// |x| by clearing the sign bit, as std::abs does (−0 gives +0).
template <class V>
OCTOSIM_BATCH_INLINE V abs(V x) {
  using I = Int<V>;
  return reinterpret_cast<V>(reinterpret_cast<I>(x) & (I{} + 0x7fffffffffffffffLL));
}

/// The correctly rounded square root per lane; Sqrt<V>::of is defined per width by the caller
/// (an instruction for the width, which must be inlined into a function built for it).
template <class V>
struct Sqrt;

template <class V>
struct Rotors {
  V u[4];
  V omega_bar;
};

/// The signs of A's entries (coaxial_x_effectiveness): row i is sign × (1, k, k, κ)[i].
inline constexpr double kMixerSign[4][kRotors] = {{1, 1, 1, 1, 1, 1, 1, 1},
                                                  {-1, -1, -1, -1, 1, 1, 1, 1},
                                                  {-1, -1, 1, 1, 1, 1, -1, -1},
                                                  {-1, 1, 1, -1, -1, 1, 1, -1}};

template <class V>
struct Kernel {
  const Group& g;
  // What derivative() derives from the parameters, once per step (the same expressions).
  V neg_k1_m, neg_k2_m, neg_k3_m, roll, pitch, yaw, k4_ix, k5_iy, k6_iz, a6, a9;
  V mixer[4][kRotors];
  V wind[kSamples][3];  // wind_scale × W
  bool lag;

  OCTOSIM_BATCH_INLINE V row(int r) const { return load<V>(g.v[r]); }
  OCTOSIM_BATCH_INLINE V par(int k) const { return row(kRowParam + k); }
  OCTOSIM_BATCH_INLINE V sample(int s, int k) const { return row(kRowSample + s * kSampleValues + k); }

  OCTOSIM_BATCH_INLINE explicit Kernel(const Group& group) : g(group), lag(group.lag) {
    const V m = par(kMass), ix = par(kIx), iy = par(kIy), iz = par(kIz);
    neg_k1_m = -par(kK1) / m;
    neg_k2_m = -par(kK2) / m;
    neg_k3_m = -par(kK3) / m;
    roll = (iy - iz) / ix;
    pitch = (iz - ix) / iy;
    yaw = (ix - iy) / iz;
    k4_ix = par(kK4) / ix;
    k5_iy = par(kK5) / iy;
    k6_iz = par(kK6) / iz;
    a6 = -par(kGyro) * par(kRotorInertia) / ix;
    a9 = par(kGyro) * par(kRotorInertia) / iy;
    const V base[4] = {splat<V>(1.0), par(kArmK), par(kArmK), par(kKappa)};
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < kRotors; ++j) mixer[i][j] = kMixerSign[i][j] * base[i];
    // (47)'s W as an acceleration, or with `wind_as = force` divided by the mass in force.
    const V per_mass = 1.0 / m;
    for (int s = 0; s < kSamples; ++s) {
      const V scale = sample(s, 9) != 0.0 ? per_mass : splat<V>(1.0);
      for (int k = 0; k < 3; ++k) wind[s][k] = scale * sample(s, k);
    }
  }

  /// rotor_output of the isolated thrusts λ × rotor: u = A λF (49) and Ω̄ (residual_rotor_speed).
  OCTOSIM_BATCH_INLINE Rotors<V> rotors(const V* rotor) const {
    V iso[kRotors];
    for (int j = 0; j < kRotors; ++j) iso[j] = row(kRowLambda + j) * rotor[j];
    Rotors<V> r;
    for (int i = 0; i < 4; ++i) {  // Eigen's fixed-size product: A(i,0) x0 + A(i,1) x1 + ... in order
      V acc = mixer[i][0] * iso[0];
      for (int j = 1; j < kRotors; ++j) acc = acc + mixer[i][j] * iso[j];
      r.u[i] = acc;
    }
    static constexpr double kSign[kRotors] = {-1, +1, +1, -1, -1, +1, +1, -1};
    const V lift = par(kLift);
    V sum = splat<V>(0.0);
    for (int j = 0; j < kRotors; ++j) {
      const V f = iso[j] < 0.0 ? splat<V>(0.0) : iso[j];  // std::max(F, 0.0)
      sum = sum + kSign[j] * Sqrt<V>::of(f / lift);
    }
    r.omega_bar = sum;
    return r;
  }

  /// OctorotorPlant::derivative at x for sample s, without the air.
  OCTOSIM_BATCH_INLINE void derivative(const V (&x)[kStates], const Rotors<V>& r, int s,
                                       V (&d)[kStates]) const {
    constexpr int W = kLanes<V>;
    alignas(64) double angle[3][W], c[3][W], sn[3][W];
    store(angle[0], x[kPhi]);
    store(angle[1], x[kTheta]);
    store(angle[2], x[kPsi]);
    const int filled = g.filled < W ? g.filled : W;
    for (int i = 0; i < filled; ++i)
      for (int k = 0; k < 3; ++k) {
        // libm per lane, as the scalar step calls it (GCC makes each pair one sincos there and here).
        c[k][i] = std::cos(angle[k][i]);
        sn[k][i] = std::sin(angle[k][i]);
      }
    for (int i = filled; i < W; ++i)  // idle lanes: any finite value
      for (int k = 0; k < 3; ++k) c[k][i] = sn[k][i] = c[k][0];
    const V cphi = load<V>(c[0]), sphi = load<V>(sn[0]);
    const V cth = load<V>(c[1]), sth = load<V>(sn[1]);
    const V cpsi = load<V>(c[2]), spsi = load<V>(sn[2]);
    const V u1 = cphi * sth * cpsi + sphi * spsi;
    const V u2 = cphi * sth * spsi - sphi * cpsi;
    // drag_sq: φ̇² as φ̇ φ̇, or φ̇|φ̇| under rotational_drag = signed

    const auto is_signed = par(kSignedDrag) != 0.0;
    const V dphi = x[kDphi], dtheta = x[kDtheta], dpsi = x[kDpsi];
    const V m = par(kMass);
    const V* u = r.u;
    const V* w = wind[s];
    d[kX] = x[kDx];
    d[kDx] = neg_k1_m * x[kDx] + u[0] / m * u1 + w[0] + sample(s, 3);  // (47)
    d[kY] = x[kDy];
    d[kDy] = neg_k2_m * x[kDy] + u[0] / m * u2 + w[1] + sample(s, 4);
    d[kZ] = x[kDz];
    d[kDz] = neg_k3_m * x[kDz] + cphi * cth / m * u[0] - par(kGravity) + w[2] + sample(s, 5);
    d[kPhi] = dphi;
    d[kDphi] = roll * dtheta * dpsi - k4_ix * (dphi * (is_signed ? abs(dphi) : dphi)) +
               a6 * r.omega_bar * dtheta + u[1] / par(kIx) + sample(s, 6);
    d[kTheta] = dtheta;
    d[kDtheta] = pitch * dphi * dpsi - k5_iy * (dtheta * (is_signed ? abs(dtheta) : dtheta)) +
                 a9 * r.omega_bar * dphi + u[2] / par(kIy) + sample(s, 7);
    d[kPsi] = dpsi;
    d[kDpsi] = yaw * dphi * dtheta - k6_iz * (dpsi * (is_signed ? abs(dpsi) : dpsi)) + u[3] / par(kIz) +
               sample(s, 8);
    for (int j = 0; j < kRotors; ++j) {
      const int k = kRigidBodyStates + j;
      d[k] = lag ? (row(kRowCommanded + j) - x[k]) / par(kMotorTau) : splat<V>(0.0);
    }
  }

  /// OctorotorPlant::step: the rotors held over the step without a lag, per stage with one.
  OCTOSIM_BATCH_INLINE void step(double h, Group& out) const {
    V s[kStates], k1[kStates], k2[kStates], k3[kStates], k4[kStates], x[kStates];
    for (int i = 0; i < kStates; ++i) s[i] = row(kRowState + i);
    V commanded[kRotors];
    for (int j = 0; j < kRotors; ++j) commanded[j] = row(kRowCommanded + j);
    const Rotors<V> held = lag ? Rotors<V>{} : rotors(commanded);
    const V half = splat<V>(0.5 * h), whole = splat<V>(h), sixth = splat<V>(h / 6.0);
    derivative(s, lag ? rotors(s + kRigidBodyStates) : held, 0, k1);
    for (int i = 0; i < kStates; ++i) x[i] = s[i] + half * k1[i];
    derivative(x, lag ? rotors(x + kRigidBodyStates) : held, 1, k2);
    for (int i = 0; i < kStates; ++i) x[i] = s[i] + half * k2[i];
    derivative(x, lag ? rotors(x + kRigidBodyStates) : held, 1, k3);
    for (int i = 0; i < kStates; ++i) x[i] = s[i] + whole * k3[i];
    derivative(x, lag ? rotors(x + kRigidBodyStates) : held, 2, k4);
    for (int i = 0; i < kStates; ++i)
      store(out.v[kRowState + i], s[i] + sixth * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
  }
};

}  // namespace octosim::sim::batch

#pragma GCC diagnostic pop
