#pragma once
/// Fault detection and isolation of a rotor's effectiveness loss (`fdi`), from the angular
/// accelerations the IMU sees against those the commanded thrusts predict.
///
/// What it knows: the controller's prior inertias (controller.prior, never the plant's), the
/// mixer A of (49) as the allocator has it, the thrusts the allocator commanded (not those the
/// rotors applied), the effectiveness λ̂ the allocator currently believes, and the estimator's
/// bias-corrected rates as the Euler angle rates η̇ = (φ̇, θ̇, ψ̇) of (47).
///
/// Residual: a generalised-momentum observer on the torque channels of (47), per axis i with the
/// prior inertia J_i, a first-order filter of the unexplained acceleration with no differentiation
/// of the noisy rates:
///     r1 = K (η̇ − η̇(0) − ∫ (a_pred + r1) dt),   a_pred = (B diag(λ̂) F_cmd) ./ J + c(η̇)
/// B the roll, pitch and yaw rows of A (u4, u5, u6 of (49)), c the coupling terms of (47):
/// c = (a4 θ̇ψ̇, a7 φ̇ψ̇, a10 φ̇θ̇) with the prior's a4 = (Iy − Iz)/Ix, a7, a10 (the drag and
/// gyroscopic terms are ~1e-3 of these near hover and left out, as control/nominal_model.hpp does).
/// Then r = K/(s + K) r1, a second stage at the same bandwidth: the first alone passes the gyro's
/// white noise at K σ (≈ 0.4 rad/s² at K = 50 rad/s, 1 kHz), two stages at ≈ 0.04 rad/s², well
/// under the smallest signature isolation needs (the yaw difference of coaxial partners below).
/// A constant gyro bias cancels in the differences, so the bias estimate matters little here.
///
/// Signatures: a loss μ_k = 1 − λ_k of rotor k shows as r ≈ −μ_k s_k, where s_k is the same two
/// filters applied to b_k F_cmd,k ./ J (b_k the column k of B): rotor k's column scaled by its
/// commanded thrust. For the coaxial X airframe all eight are distinct: the roll and pitch signs
/// name the arm (≈ 7.6 rad/s² each for a lost hover rotor of 1.96 N), the sign of the yaw torque
/// κ F (κ = K_d/K_p ≈ 0.0108 m, ≈ 0.28 rad/s²) names the rotor of the pair.
///
/// Why the torque channels only: the thrust channel (specific force against ΣF/m) sees the paper's
/// +50 % mass step at 60 s as a loss on every rotor, and a rotor loss is already told apart by its
/// torques. The torque disturbances d_i = 0.1 W_i (≤ 0.1 rad/s²) stay far under the threshold.
///
/// The inertia the prior does not know: with the paper's +75 % inertia from 60 s the vehicle turns
/// only 1/1.75 of what is predicted, r = −γ q with γ = 1 − J/J_true = 0.43 and q the predicted
/// acceleration (B diag(λ̂) F_cmd ./ J through the same filters): the manoeuvres against the wind
/// then leave residuals of 3-4 rad/s² along an arm's (±1, ±1) roll-pitch direction, which rotor
/// faults would be isolated from (measured: 3 false alarms on paper with imu_mocap, 88 with
/// imu_gnss). So γ̂ is learnt per axis, a least squares of r on −q with forgetting over
/// `inertia_time` (0.3 s), ridge-regularised where q is too small to tell (γ̂ → 0), and held while
/// a residual is being confirmed or refined; the detector works on e = r + γ̂ ⊙ q and takes a
/// loss of rotor k as −(1 − γ̂) ⊙ s_k. On paper max |e| is 0.27 rad/s² before 60 s and under 0.9
/// after (seeds 1-4, imu_gnss), against the 1.5 threshold.
///
/// Decision (one control step at a time, nothing allocated):
///   1. Detection: |e| > threshold for `persistence` seconds.
///   2. Isolation: for each rotor k, the (ridge) least-squares loss increment
///      δ_k = −⟨e, s'_k⟩ / (|s'_k|² + ε), s'_k = (1 − γ̂) ⊙ s_k, clamped to [−μ̂_k, 1 − μ̂_k] (λ̂
///      stays in [0, 1]), leaves |e + δ_k s'_k|²; the rotor leaving the least is taken if its fit
///      explains at least `min_explained` of |e|² (a residual no single rotor explains is not a
///      rotor fault). ε, the residual's noise squared, keeps the estimate of a rotor the allocator
///      has stopped (too little signature to say anything) where it is.
///   3. First estimate, at once: at the threshold crossing the filters are still rising (the
///      direction of e is right, its size not yet: δ_k alone would be about half the loss). A step
///      loss μ that began τ ago has risen to h1 = 1 − e^−x through the first stage and to
///      h2 = 1 − e^−x (1 + x) through both (x = K τ); the ratio of the two stages' projections on
///      s'_k, h2/h1, gives x, and δ = (projection of e) / h2(x) the loss. λ̂_k ← 1 − (μ̂_k + δ) is
///      told to the allocator at once. [Our improvement on isolating with δ_k: within 0.02 of a
///      total loss 30 ms after it, where δ_k says 0.5.]
///   4. Refinement: from then on the prediction uses the new λ̂, and what is left,
///      −(μ_k − μ̂_k) s'_k, settles along the same column; `refine_after` seconds later (0.15 s:
///      7.5 filter time constants, the memory of the time before the isolation down to 0.5 %):
///      first the isolation is withdrawn from the filters' states (as if never told; exact for
///      linear filters) and rotor k and its coaxial partner are fitted to that residual again:
///      the settled filters show their yaw difference (≈ 0.28 μ rad/s²) far better than the
///      crossing did, where noise and the yaw disturbance can pick the wrong one of the pair (seen
///      for λ = 0.5 on paper after 60 s). If the partner explains it better the isolation moves
///      to it (rotor k given back its λ̂); otherwise k's λ̂ is refined. Either way the states are
///      then set as if the final λ̂ had been predicted with all along, so e is ≈ 0 at once.
///      Detection is held off meanwhile, then resumes: a λ̂ still wrong leaves a residual along
///      the same column and is estimated again.
/// Motor lag: with `motor_tau_prior` τ̂ > 0 the rotors are taken to follow τ̂ Ḟ = F_cmd − F (a
/// prior, never the plant's motor_tau), from rest. F_cmd held over the period, the mean thrust
/// F̄ = F_cmd + (F − F_cmd) τ̂/dt (1 − e^−dt/τ̂), exact, takes the command's place in a_pred and in the
/// signatures; without it every fast change of the command is an unexplained torque (on paper with
/// τ = 30 ms and the EKF: 12-26 false alarms a flight). A loss still enters as a step (the plant
/// scales the lagged thrust). The refinement then waits ln 200 τ̂ more: a rotor just stopped keeps
/// giving its decaying lagged thrust, a tail too small for the pair's yaw difference to show.
/// τ̂ = 0 predicts from the command itself, bit for bit as without the lag model.
/// A fault the allocator is told of by other means (the run's config, a live command) enters
/// a_pred from the step it is known, as it enters the plant, and leaves no residual.
/// The air between the rotors: with a RotorAirModel (the flight controller's model of its
/// airframe's coaxial interference, given when the allocator is told it) the roll and pitch rows
/// of a_pred take each rotor's thrust as the air leaves it of its free-air thrust λ̂_j F̄_j, pair
/// by pair, and the yaw row the free-air thrust (the interference changes a rotor's thrust, not
/// the torque its motor turns it with: sim/coaxial_pair.hpp). λ̂ is then the rotors' own
/// effectiveness, without the air's factors. A rotor lost whole frees its partner from its wake,
/// and the partner gives more thrust: so the signature of rotor k is what its pair gives with k
/// at its command less what the pair gives with k stopped (the partner as it is), the secant of
/// a whole loss, not b_k F̄_k alone: exact for a rotor lost whole, the chord for a partial loss
/// (whose estimate then errs towards the larger loss, the partner's gain being steepest as the
/// rotor nears 0: on sensor_fusion, λ 0.25 is estimated 0.0-0.17). Without the model, bit for bit as before.

#include <Eigen/Core>

#include "estimation/fdi_config.hpp"

namespace octosim::estimation {

inline constexpr int kFdiRotors = 8;
using Mixer = Eigen::Matrix<double, 4, kFdiRotors>;        // A of (49): u3, u4, u5, u6 rows
using RotorVector = Eigen::Matrix<double, kFdiRotors, 1>;  // per rotor: thrusts, λ
using Signatures = Eigen::Matrix<double, 3, kFdiRotors>;

/// What a step decided: nothing, a rotor isolated (or an isolation moved to its partner:
/// `cleared`), or its λ̂ refined.
struct FdiDecision {
  enum class Kind { none, detected, refined };
  Kind kind = Kind::none;
  int rotor = -1;           // 0-based
  double lambda_hat = 1.0;  // the rotor's new effectiveness estimate
  int cleared = -1;         // a rotor isolated before and found healthy instead (its partner), or −1
  double cleared_lambda = 1.0;
};

/// What the air leaves of each rotor's free-air thrust, pair by pair: rotors 2p (upper) and
/// 2p + 1 (lower) of arm p. Implemented where the airframe's model lives (the engine), so this
/// layer knows no aerodynamics.
class RotorAirModel {
 public:
  virtual ~RotorAirModel() = default;
  /// The thrust factors T/F of a pair's upper and lower rotor at their free-air thrusts [N].
  virtual void pair_factors(double upper, double lower, double& upper_factor, double& lower_factor) const = 0;
};

class FaultDetector {
 public:
  /// `inertia` the prior (Ix, Iy, Iz), `dt` the control period. Throws std::invalid_argument on a
  /// non-positive inertia or dt, or a bandwidth with bandwidth · dt ≥ 1 (the discrete filters
  /// would ring).
  /// `air`, when not null, must outlive the detector.
  FaultDetector(const FdiConfig& config, const Mixer& mixer, const Eigen::Vector3d& inertia, double dt,
                const RotorAirModel* air = nullptr);

  /// One control step: `rates` the Euler angle rates measured now, `commanded` the thrusts the
  /// allocator just output for the coming period, `known_lambda` the effectiveness it used for
  /// them. The rates are compared with what the previous step's command predicted. Does not
  /// allocate.
  FdiDecision step(const Eigen::Vector3d& rates, const RotorVector& commanded,
                   const RotorVector& known_lambda);

  /// The unexplained residual e = r + γ̂ ⊙ q [rad/s²] (roll, pitch, yaw) after the last step.
  const Eigen::Vector3d& residual() const { return e2_; }
  /// γ̂ per axis: the share of the predicted angular acceleration the vehicle does not show.
  const Eigen::Vector3d& inertia_ratio() const { return ratio_; }
  /// The effectiveness the detector believes now.
  const RotorVector& lambda_hat() const { return lambda_; }

 private:
  /// The best single-rotor fit of the residual; rotor −1 when none explains enough.
  struct Fit {
    int rotor = -1;
    double delta = 0.0;  // increment of μ̂
  };
  Fit isolate() const;
  double fit_rotor(int k, double& delta) const;
  double rise_corrected(int k, double delta) const;
  void shift(int k, double delta);
  /// The thrusts the rotors are predicted to have given over the last period: the command, or
  /// with a motor_tau_prior the command through that lag (advances the lag's state).
  const RotorVector& thrust_over_last_period();
  /// The angular acceleration pair p gives at the free-air thrusts (upper, lower), through the air.
  Eigen::Vector3d pair_acceleration(int p, double upper, double lower) const;
  /// a_pred's torque term and each rotor's signature through the air (air_ set).
  Eigen::Vector3d through_air(const RotorVector& thrust, Signatures& signatures) const;

  FdiConfig config_;
  double dt_, k_dt_;
  Eigen::Vector3d coupling_;  // a4, a7, a10 of (47) from the prior
  Signatures b_;              // the roll, pitch, yaw rows of A, divided by the inertias
  bool started_ = false;
  Eigen::Vector3d prev_rates_ = Eigen::Vector3d::Zero();
  RotorVector prev_cmd_ = RotorVector::Zero();
  RotorVector lambda_ = RotorVector::Ones();
  Eigen::Vector3d r1_ = Eigen::Vector3d::Zero(), r2_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d q1_ = Eigen::Vector3d::Zero(), q2_ = Eigen::Vector3d::Zero();
  Signatures s1_ = Signatures::Zero(), s2_ = Signatures::Zero();
  double forget_;
  Eigen::Vector3d mean_qq_ = Eigen::Vector3d::Zero(), mean_rq_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d ratio_ = Eigen::Vector3d::Zero();  // γ̂
  Eigen::Vector3d e2_ = Eigen::Vector3d::Zero();
  long long over_ = 0;          // consecutive steps above the threshold
  long long persist_steps_;     // steps of persistence before isolating
  long long refine_steps_;      // steps from an isolation to its refinement
  long long refine_in_ = -1;    // steps left until the refinement; −1 when none is pending
  int refining_ = -1;           // the rotor being refined
  double lambda_before_ = 1.0;  // its λ̂ before the isolation
  bool lagged_ = false;         // a motor_tau_prior > 0
  double lag_decay_ = 0.0;      // e^(−dt/τ)
  double lag_mean_ = 1.0;       // τ/dt (1 − e^(−dt/τ)): the share of the gap left on average
  RotorVector rotor_ = RotorVector::Zero();  // the predicted rotor thrusts (from rest)
  RotorVector mean_thrust_ = RotorVector::Zero();
  const RotorAirModel* air_ = nullptr;
  Signatures air_signatures_ = Signatures::Zero();
};

}  // namespace octosim::estimation
