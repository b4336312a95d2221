#include "control/adaptive_subsystem.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "control/fuzzy/rule_passes.hpp"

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

constexpr std::array<Bound, 4> kBounds{Bound::left, Bound::right, Bound::left, Bound::right};

}  // namespace

AdaptiveSubsystem::AdaptiveSubsystem(const AdaptiveAxisConfig& config, const Footprint& footprint,
                                     TypeReduction method, double theta_f_init, double theta_g_init,
                                     double dt)
    : config_(validated(config)),
      dt_(dt),
      fls_(config.range, footprint),
      hitting_(config.beta),
      method_(method) {
  if (method != TypeReduction::fast) {
    for (auto& r : reducers_) r = make_type_reducer(method);
  }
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

std::array<rule_passes::LawSlot, 4> AdaptiveSubsystem::laws(const std::array<RuleVector*, 4>& theta) const {
  std::array<rule_passes::LawSlot, 4> out;
  for (std::size_t k = 0; k < 4; ++k)
    out[k] = {theta[k]->data(), xi_[k].data(), step_[k].rate, step_[k].low, step_[k].high};
  return out;
}

AdaptiveState AdaptiveSubsystem::state() const {
  if (!step_pending_) return state_;
  AdaptiveState now = state_;
  const auto step = laws({&now.theta_fl, &now.theta_fr, &now.theta_gl, &now.theta_gr});
  rule_passes::step_and_project(step.data(), 4, firing_.size);
  return now;
}

SubsystemOutput AdaptiveSubsystem::compute(const SubsystemInput& in) {
  fls_.fire(in.y, in.y_dot, firing_);  // (21)-(23), shared by F̂ and ĝ
  const std::array<const RuleVector*, 4> theta{&state_.theta_fl, &state_.theta_fr, &state_.theta_gl,
                                               &state_.theta_gr};
  std::array<double, 4> y;
  const auto pending = laws({&state_.theta_fl, &state_.theta_fr, &state_.theta_gl, &state_.theta_gr});
  const rule_passes::LawSlot* step = step_pending_ ? pending.data() : nullptr;
  step_pending_ = false;
  if (method_ == TypeReduction::fast) {
    FixedPointReducer::reduce_four(fixed_point_, kBounds, theta, firing_, y, xi_scale_, xi_, step);
  } else {
    if (step) rule_passes::step_and_project(step, 4, firing_.size);
    for (std::size_t k = 0; k < 4; ++k) {
      y[k] = reducers_[k]->reduce(kBounds[k], *theta[k], firing_, xi_[k]);
      xi_scale_[k] = 1.0;
    }
  }

  SubsystemOutput out;
  out.f_hat = 0.5 * (y[kFl] + y[kFr]);  // (29), (28)
  out.g_hat = 0.5 * (y[kGl] + y[kGr]);  // (30)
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
  const std::array<double, 4>& gamma = config_.gamma;
  const double mf = config_.theta_f_bound;
  const double g_min = config_.theta_g_bounds[0], g_max = config_.theta_g_bounds[1];
  // ξ_k = xi_scale_[k] · xi_[k]: the scale joins the rate. The g-laws need the control that
  // acted; while a clamp or a saturation decided it, adapting on it would wind θ_g to its bound
  // (§7), so they hold still (a zero rate).
  step_ = {
      PendingStep{dt_ * gamma[0] * s_ * xi_scale_[kFl], -mf, mf},                                     // (32)
      PendingStep{dt_ * gamma[1] * s_ * xi_scale_[kFr], -mf, mf},                                     // (33)
      PendingStep{(limited ? 0.0 : dt_ * gamma[2] * s_ * u_applied) * xi_scale_[kGl], g_min, g_max},  // (34)
      PendingStep{(limited ? 0.0 : dt_ * gamma[3] * s_ * u_applied) * xi_scale_[kGr], g_min, g_max},  // (35)
  };
  step_pending_ = true;
}

}  // namespace octosim::control
