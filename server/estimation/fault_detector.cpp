#include "estimation/fault_detector.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace octosim::estimation {

FaultDetector::FaultDetector(const FdiConfig& config, const Mixer& mixer, const Eigen::Vector3d& inertia,
                             double dt)
    : config_(config), dt_(dt), k_dt_(config.bandwidth * dt), inertia_(inertia) {
  if (!(dt > 0.0)) throw std::invalid_argument("FaultDetector: dt must be > 0");
  if (!(inertia.minCoeff() > 0.0)) throw std::invalid_argument("FaultDetector: inertias must be > 0");
  if (!(k_dt_ > 0.0 && k_dt_ < 1.0))
    throw std::invalid_argument("FaultDetector: bandwidth × dt must be in (0, 1)");
  const double ix = inertia[0], iy = inertia[1], iz = inertia[2];
  coupling_ = {(iy - iz) / ix, (iz - ix) / iy, (ix - iy) / iz};           // a4, a7, a10 of (47)
  for (int i = 0; i < 3; ++i) b_.row(i) = mixer.row(i + 1) / inertia[i];  // u4, u5, u6 of (49) over J
  persist_steps_ = std::max<long long>(1, std::llround(config.persistence / dt));
  refine_steps_ =
      config.refine_after > 0.0 ? std::max<long long>(1, std::llround(config.refine_after / dt)) : 0;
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
  const Eigen::Vector3d a_pred = b_ * lambda_.cwiseProduct(prev_cmd_) + c;
  // Momentum observer, forward Euler: r1 ← r1 + K (Δη̇ − (a_pred + r1) dt), and its second stage.
  const double k = config_.bandwidth;
  r1_ += k * (rates - prev_rates_ - (a_pred + r1_) * dt_);
  r2_ += k_dt_ * (r1_ - r2_);
  // The signatures through the same two filters: what each rotor's commanded share produced.
  s1_ += k_dt_ * (b_ * prev_cmd_.asDiagonal() - s1_);
  s2_ += k_dt_ * (s1_ - s2_);
  prev_rates_ = rates;
  prev_cmd_ = commanded;
  lambda_ = known_lambda;  // what the allocator used for `commanded`: the prediction of the next period

  if (refine_in_ >= 0) {
    if (refine_in_-- > 0) return {};
    double delta = 0.0;
    const int rotor = refining_;
    fit_rotor(rotor, delta);
    // The loss has been there over all the filters' memory by now: the residual is made what it
    // would be had the refined λ̂ been predicted with all along (exact for the linear filters),
    // instead of leaving the explained part to decay through them.
    r1_ += delta * s1_.col(rotor);
    r2_ += delta * s2_.col(rotor);
    refining_ = -1;
    over_ = 0;
    return apply(FdiDecision::Kind::refined, rotor, delta);
  }
  if (r2_.norm() <= config_.threshold) {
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
  return apply(FdiDecision::Kind::detected, fit.rotor, rise_corrected(fit.rotor, fit.delta));
}

double FaultDetector::fit_rotor(int k, double& delta) const {
  const auto s = s2_.col(k);
  const double ss = s.squaredNorm();
  if (!(ss > 0.0)) {
    delta = 0.0;
    return r2_.squaredNorm();
  }
  const double mu = 1.0 - lambda_[k];
  delta = std::clamp(-r2_.dot(s) / ss, -mu, 1.0 - mu);  // λ̂ stays in [0, 1]
  return (r2_ + delta * s).squaredNorm();
}

FaultDetector::Fit FaultDetector::isolate() const {
  Fit best;
  double best_left = std::numeric_limits<double>::infinity();
  for (int k = 0; k < kFdiRotors; ++k) {
    double delta = 0.0;
    const double left = fit_rotor(k, delta);
    if (left < best_left) best_left = left, best = {k, delta};
  }
  const double total = r2_.squaredNorm();
  if (best.rotor < 0 || best.delta == 0.0 || best_left > (1.0 - config_.min_explained) * total) return {};
  return best;
}

double FaultDetector::rise_corrected(int k, double delta) const {
  // The loss seen through each stage so far, as increments of μ̂ along rotor k's signature.
  const auto s1 = s1_.col(k), s2 = s2_.col(k);
  const double ss1 = s1.squaredNorm(), ss2 = s2.squaredNorm();
  if (!(ss1 > 0.0 && ss2 > 0.0)) return delta;
  const double p1 = -r1_.dot(s1) / ss1, p2 = -r2_.dot(s2) / ss2;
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

FdiDecision FaultDetector::apply(FdiDecision::Kind kind, int rotor, double delta) {
  lambda_[rotor] = std::clamp(lambda_[rotor] - delta, 0.0, 1.0);
  return {kind, rotor, lambda_[rotor]};
}

}  // namespace octosim::estimation
