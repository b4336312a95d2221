#include "estimation/fault_detector.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace octosim::estimation {

namespace {
// Below this mean square of the predicted acceleration [(rad/s²)²] (≈ the residual's own noise,
// 0.2 rad/s² rms) the manoeuvres cannot tell an inertia mismatch from noise: γ̂ shrinks to 0.
constexpr double kRatioRegularisation = 0.05;
// The residual's noise, squared [(rad/s²)²]: the ridge of the loss fits.
constexpr double kFitRegularisation = 0.04;
constexpr double kRatioMin = -1.0, kRatioMax = 0.9;  // J/J_true in [0.1, 2]
}  // namespace

FaultDetector::FaultDetector(const FdiConfig& config, const Mixer& mixer, const Eigen::Vector3d& inertia,
                             double dt, const RotorAirModel* air)
    : config_(config), dt_(dt), k_dt_(config.bandwidth * dt), air_(air) {
  if (!(dt > 0.0)) throw std::invalid_argument("FaultDetector: dt must be > 0");
  if (!(inertia.minCoeff() > 0.0)) throw std::invalid_argument("FaultDetector: inertias must be > 0");
  if (!(k_dt_ > 0.0 && k_dt_ < 1.0))
    throw std::invalid_argument("FaultDetector: bandwidth × dt must be in (0, 1)");
  if (!(config.inertia_time > 0.0)) throw std::invalid_argument("FaultDetector: inertia_time must be > 0");
  const double ix = inertia[0], iy = inertia[1], iz = inertia[2];
  coupling_ = {(iy - iz) / ix, (iz - ix) / iy, (ix - iy) / iz};           // a4, a7, a10 of (47)
  for (int i = 0; i < 3; ++i) b_.row(i) = mixer.row(i + 1) / inertia[i];  // u4, u5, u6 of (49) over J
  persist_steps_ = std::max<long long>(1, std::llround(config.persistence / dt));
  if (!(config.motor_tau_prior >= 0.0))
    throw std::invalid_argument("FaultDetector: motor_tau_prior must be >= 0");
  // A lagged rotor the allocator has just stopped keeps giving (and being predicted to give) a
  // decaying e^(−t/τ) thrust: the refinement waits until that memory too is down to the 0.5 %
  // refine_after leaves of the filters', ln 200 τ more. Fitted on that tail, the pair's small yaw
  // difference drowns in the yaw noise and the isolation could move to the healthy partner.
  const double refine_after =
      config.refine_after + (config.motor_tau_prior > 0.0 ? std::log(200.0) * config.motor_tau_prior : 0.0);
  refine_steps_ = config.refine_after > 0.0 ? std::max<long long>(1, std::llround(refine_after / dt)) : 0;
  forget_ = std::min(1.0, dt / config.inertia_time);
  lagged_ = config.motor_tau_prior > 0.0;
  if (lagged_) {
    lag_decay_ = std::exp(-dt / config.motor_tau_prior);
    lag_mean_ = config.motor_tau_prior / dt * (1.0 - lag_decay_);
  }
}

const RotorVector& FaultDetector::thrust_over_last_period() {
  if (!lagged_) return prev_cmd_;
  // τ Ḟ = F_cmd − F with F_cmd held over the period, solved exactly: the mean over the period
  // (what the change of rate integrates) and the value at its end.
  const RotorVector gap = rotor_ - prev_cmd_;
  mean_thrust_ = prev_cmd_ + lag_mean_ * gap;
  rotor_ = prev_cmd_ + lag_decay_ * gap;
  return mean_thrust_;
}

Eigen::Vector3d FaultDetector::pair_acceleration(int p, double upper, double lower) const {
  const int u = 2 * p, l = u + 1;
  double fu = 1.0, fl = 1.0;
  air_->pair_factors(upper, lower, fu, fl);
  Eigen::Vector3d a = b_.col(u) * (upper * fu) + b_.col(l) * (lower * fl);
  a[2] = b_(2, u) * upper + b_(2, l) * lower;  // the motors' torque: the free-air thrusts'
  return a;
}

Eigen::Vector3d FaultDetector::through_air(const RotorVector& thrust, Signatures& signatures) const {
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
  for (int p = 0; p < kFdiRotors / 2; ++p) {
    const int u = 2 * p, l = u + 1;
    const double tu = lambda_[u] * thrust[u], tl = lambda_[l] * thrust[l];
    const Eigen::Vector3d both = pair_acceleration(p, tu, tl);
    torque += both;
    // The secant of a whole loss at this command, the partner as it is: exact for a rotor lost
    // whole however the partner's thrust bends with it, the chord for a partial loss. A rotor
    // believed whole is at its command already (each evaluation is a Newton solve of the pair).
    const Eigen::Vector3d u_whole = lambda_[u] == 1.0 ? both : pair_acceleration(p, thrust[u], tl);
    const Eigen::Vector3d l_whole = lambda_[l] == 1.0 ? both : pair_acceleration(p, tu, thrust[l]);
    signatures.col(u) = u_whole - pair_acceleration(p, 0.0, tl);
    signatures.col(l) = l_whole - pair_acceleration(p, tu, 0.0);
  }
  return torque;
}

FdiDecision FaultDetector::step(const Eigen::Vector3d& rates, const RotorVector& commanded,
                                const RotorVector& known_lambda) {
  if (!started_) {
    started_ = true;
    prev_rates_ = rates;
    prev_cmd_ = commanded;
    lambda_ = known_lambda;
    return {};
  }
  // The acceleration the last period's command predicts, (47) with the prior, at the last rates.
  const Eigen::Vector3d& w = prev_rates_;
  const Eigen::Vector3d c(coupling_[0] * w[1] * w[2], coupling_[1] * w[0] * w[2], coupling_[2] * w[0] * w[1]);
  const RotorVector& thrust = thrust_over_last_period();
  const Eigen::Vector3d torque =
      air_ ? through_air(thrust, air_signatures_) : Eigen::Vector3d(b_ * lambda_.cwiseProduct(thrust));
  // Momentum observer, forward Euler: r1 ← r1 + K (Δη̇ − (a_pred + r1) dt), and its second stage.
  const double gain = config_.bandwidth;
  r1_ += gain * (rates - prev_rates_ - (torque + c + r1_) * dt_);
  r2_ += k_dt_ * (r1_ - r2_);
  // The same two filters on what the rotors were predicted to do, all together and each alone.
  q1_ += k_dt_ * (torque - q1_);
  q2_ += k_dt_ * (q1_ - q2_);
  if (air_)
    s1_ += k_dt_ * (air_signatures_ - s1_);
  else
    s1_ += k_dt_ * (b_ * thrust.asDiagonal() - s1_);
  s2_ += k_dt_ * (s1_ - s2_);
  prev_rates_ = rates;
  prev_cmd_ = commanded;
  lambda_ = known_lambda;  // what the allocator used for `commanded`: the prediction of the next period
  // The inertia ratio: least squares of r on −q per axis, forgetting over inertia_time. Held
  // while a residual is being confirmed or a loss refined: it is a fault's then, and the change
  // of q that telling the allocator brings would make it look like an inertia's.
  const bool hold = refine_in_ >= 0 || (over_ > 0 && over_ < persist_steps_);
  if (!hold) {
    mean_qq_ += forget_ * (q2_.cwiseProduct(q2_) - mean_qq_);
    mean_rq_ += forget_ * (r2_.cwiseProduct(q2_) - mean_rq_);
    for (int i = 0; i < 3; ++i)
      ratio_[i] = std::clamp(-mean_rq_[i] / (mean_qq_[i] + kRatioRegularisation), kRatioMin, kRatioMax);
  }
  e2_ = r2_ + ratio_.cwiseProduct(q2_);

  if (refine_in_ >= 0) {
    if (refine_in_-- > 0) return {};
    // The loss has been there over all the filters' memory by now. First the residual as if the
    // isolation had not been told (its increment withdrawn over that memory), the two rotors of
    // the pair fitted to it: they differ only in the sign of their small yaw torque, which the
    // settled filters show far better than the crossing did. If the partner explains it better,
    // the isolation moves to the partner.
    const int k = refining_, partner = k ^ 1;  // rotors 1-2, 3-4, 5-6, 7-8 share an arm
    refining_ = -1;
    over_ = 0;
    const double undo = lambda_[k] - lambda_before_;
    shift(k, undo);
    double delta_k = 0.0, delta_p = 0.0;
    const double left_k = fit_rotor(k, delta_k), left_p = fit_rotor(partner, delta_p);
    if (e2_.norm() > config_.threshold && delta_p != 0.0 && left_p < left_k) {
      shift(partner, delta_p);
      FdiDecision d{FdiDecision::Kind::detected, partner, lambda_[partner]};
      d.cleared = k;
      d.cleared_lambda = lambda_[k];
      return d;
    }
    // Otherwise rotor k's estimate refined, and the residual made what it would be had the
    // refined λ̂ been predicted with all along (exact for the linear filters), instead of leaving
    // the explained part to decay through them.
    shift(k, -undo);
    fit_rotor(k, delta_k);
    shift(k, delta_k);
    return {FdiDecision::Kind::refined, k, lambda_[k]};
  }
  if (e2_.norm() <= config_.threshold) {
    over_ = 0;
    return {};
  }
  if (++over_ < persist_steps_) return {};
  const Fit fit = isolate();
  if (fit.rotor < 0) return {};  // above the threshold but no rotor's doing: keep watching
  over_ = 0;
  if (refine_steps_ > 0) {
    refining_ = fit.rotor;
    refine_in_ = refine_steps_ - 1;
  }
  lambda_before_ = lambda_[fit.rotor];
  const double delta = rise_corrected(fit.rotor, fit.delta);
  lambda_[fit.rotor] = std::clamp(lambda_[fit.rotor] - delta, 0.0, 1.0);
  return {FdiDecision::Kind::detected, fit.rotor, lambda_[fit.rotor]};
}

void FaultDetector::shift(int k, double delta) {
  // μ̂_k + δ over the whole memory: the prediction loses δ b_k F_k, the residual gains it.
  r1_ += delta * s1_.col(k);
  r2_ += delta * s2_.col(k);
  q1_ -= delta * s1_.col(k);
  q2_ -= delta * s2_.col(k);
  e2_ = r2_ + ratio_.cwiseProduct(q2_);
  lambda_[k] = std::clamp(lambda_[k] - delta, 0.0, 1.0);
}

double FaultDetector::fit_rotor(int k, double& delta) const {
  // A loss of rotor k takes (1 − γ̂) s_k off the acceleration: the inertia the rotor turns is the
  // true one, J/(1 − γ).
  const Eigen::Vector3d s = (Eigen::Vector3d::Ones() - ratio_).cwiseProduct(s2_.col(k));
  const double mu = 1.0 - lambda_[k];
  // Ridge least squares: a rotor the allocator has (nearly) stopped shows too little of its
  // signature for the residual's noise to say anything of it, and keeps its estimate.
  delta = std::clamp(-e2_.dot(s) / (s.squaredNorm() + kFitRegularisation), -mu, 1.0 - mu);  // λ̂ in [0, 1]
  return (e2_ + delta * s).squaredNorm();
}

FaultDetector::Fit FaultDetector::isolate() const {
  Fit best;
  double best_left = std::numeric_limits<double>::infinity();
  for (int k = 0; k < kFdiRotors; ++k) {
    double delta = 0.0;
    const double left = fit_rotor(k, delta);
    if (left < best_left) best_left = left, best = {k, delta};
  }
  const double total = e2_.squaredNorm();
  if (best.rotor < 0 || best.delta == 0.0 || best_left > (1.0 - config_.min_explained) * total) return {};
  return best;
}

double FaultDetector::rise_corrected(int k, double delta) const {
  // The loss seen through each stage so far, as increments of μ̂ along rotor k's signature.
  const Eigen::Vector3d scale = Eigen::Vector3d::Ones() - ratio_;
  const Eigen::Vector3d s1 = scale.cwiseProduct(s1_.col(k)), s2 = scale.cwiseProduct(s2_.col(k));
  const double ss1 = s1.squaredNorm(), ss2 = s2.squaredNorm();
  if (!(ss1 > 0.0 && ss2 > 0.0)) return delta;
  const Eigen::Vector3d e1 = r1_ + ratio_.cwiseProduct(q1_);
  const double p1 = -e1.dot(s1) / ss1, p2 = -e2_.dot(s2) / ss2;
  // A step loss x = K τ ago has risen to h1(x) = 1 − e^−x through the first stage and to
  // h2(x) = 1 − e^−x (1 + x) through both; their ratio (increasing from 0 to 1) gives x.
  const double ratio = p2 / p1;
  if (!(p1 > 0.0 && p2 > 0.0 && ratio < 1.0)) return delta;
  const auto h1 = [](double x) { return 1.0 - std::exp(-x); };
  const auto h2 = [](double x) { return 1.0 - std::exp(-x) * (1.0 + x); };
  double lo = 0.0, hi = 30.0;
  for (int i = 0; i < 50; ++i) {
    const double x = 0.5 * (lo + hi);
    (h2(x) / h1(x) < ratio ? lo : hi) = x;
  }
  const double mu = 1.0 - lambda_[k];
  return std::clamp(p2 / h2(0.5 * (lo + hi)), -mu, 1.0 - mu);
}

}  // namespace octosim::estimation
