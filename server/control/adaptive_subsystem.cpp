#include "control/adaptive_subsystem.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace octosim::control {

namespace {

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("AdaptiveSubsystem: ") + what);
}

const AdaptiveAxisConfig& validated(const AdaptiveAxisConfig& c) {
  require(c.c > 0.0 && std::isfinite(c.c), "c must be positive");
  require(c.eta >= 0.0 && std::isfinite(c.eta), "eta must be >= 0");
  for (double g : c.gamma) require(g >= 0.0 && std::isfinite(g), "gamma must be >= 0");
  require(c.theta_g_bounds[0] > 0.0 && c.theta_g_bounds[0] <= c.theta_g_bounds[1] &&
              std::isfinite(c.theta_g_bounds[1]),
          "theta_g_bounds must satisfy 0 < g_min <= g_max");
  require(c.theta_f_bound >= 0.0 && std::isfinite(c.theta_f_bound), "theta_f_bound must be >= 0");
  return c;
}

/// Euler step of one adaptive law, then the projection onto [low, high] (a box, so clamping each
/// component is the Euclidean projection).
void step_and_project(RuleVector& theta, const RuleVector& xi, double rate, double low, double high,
                      std::size_t m) {
  // min/max rather than std::clamp: the same result for these finite bounds, and a form the
  // compiler turns into packed minpd/maxpd.
  for (std::size_t l = 0; l < m; ++l) theta[l] = std::min(std::max(theta[l] + rate * xi[l], low), high);
}

}  // namespace

AdaptiveSubsystem::AdaptiveSubsystem(const AdaptiveAxisConfig& config, const Footprint& footprint,
                                     TypeReduction method, double theta_f_init, double theta_g_init,
                                     double dt)
    : config_(validated(config)),
      dt_(dt),
      fls_(config.range, footprint),
      hitting_(config.beta),
      reducers_{make_type_reducer(method), make_type_reducer(method), make_type_reducer(method),
                make_type_reducer(method)} {
  require(dt > 0.0 && std::isfinite(dt), "dt must be positive");
  require(std::fabs(theta_f_init) <= config.theta_f_bound,
          "theta_f init outside [-theta_f_bound, theta_f_bound]");
  require(theta_g_init >= config.theta_g_bounds[0] && theta_g_init <= config.theta_g_bounds[1],
          "theta_g init outside theta_g_bounds");
  state_.theta_fl.fill(theta_f_init);
  state_.theta_fr.fill(theta_f_init);
  state_.theta_gl.fill(theta_g_init);
  state_.theta_gr.fill(theta_g_init);
}

SubsystemOutput AdaptiveSubsystem::compute(const SubsystemInput& in) {
  fls_.fire(in.y, in.y_dot, firing_);  // (21)-(23), shared by F̂ and ĝ
  const double y_fl = reducers_[kFl]->reduce(Bound::left, state_.theta_fl, firing_, xi_[kFl]);
  const double y_fr = reducers_[kFr]->reduce(Bound::right, state_.theta_fr, firing_, xi_[kFr]);
  const double y_gl = reducers_[kGl]->reduce(Bound::left, state_.theta_gl, firing_, xi_[kGl]);
  const double y_gr = reducers_[kGr]->reduce(Bound::right, state_.theta_gr, firing_, xi_[kGr]);

  SubsystemOutput out;
  out.f_hat = 0.5 * (y_fl + y_fr);      // (29), (28)
  out.g_hat = 0.5 * (y_gl + y_gr);      // (30)
  out.s = in.e_dot + config_.c * in.e;  // sliding surface, (31)
  out.u = (-config_.c * in.e_dot - out.f_hat + in.yd_ddot - config_.eta * hitting_.output(out.s)) /
          out.g_hat;  // (31), (59)
  s_ = out.s;
  pending_ = true;
  return out;
}

void AdaptiveSubsystem::adapt(double u_applied, bool limited) {
  if (!pending_) return;
  pending_ = false;
  // A non-finite s or u would poison θ for good; the run is ending as diverged anyway.
  if (!std::isfinite(s_) || !std::isfinite(u_applied)) return;
  const std::size_t m = firing_.size;
  const std::array<double, 4>& gamma = config_.gamma;
  const double mf = config_.theta_f_bound;
  step_and_project(state_.theta_fl, xi_[kFl], dt_ * gamma[0] * s_, -mf, mf, m);  // (32)
  step_and_project(state_.theta_fr, xi_[kFr], dt_ * gamma[1] * s_, -mf, mf, m);  // (33)
  // The g-laws need the control that acted; while a clamp or a saturation decided it, adapting
  // on it would wind θ_g to its bound (§7), so they hold still.
  if (limited) return;
  const double g_min = config_.theta_g_bounds[0], g_max = config_.theta_g_bounds[1];
  step_and_project(state_.theta_gl, xi_[kGl], dt_ * gamma[2] * s_ * u_applied, g_min, g_max, m);  // (34)
  step_and_project(state_.theta_gr, xi_[kGr], dt_ * gamma[3] * s_ * u_applied, g_min, g_max, m);  // (35)
}

}  // namespace octosim::control
