#include "control/adaptive_subsystem.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "control/fuzzy/rule_passes.hpp"
#include "control/subsystem_internals.hpp"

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
      method_(method),
      footprint_(footprint) {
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
  out.f_yl = y[kFl];
  out.f_yr = y[kFr];
  out.g_yl = y[kGl];
  out.g_yr = y[kGr];
  out.s = in.e_dot + config_.c * in.e;  // sliding surface, (31)
  out.u = (-config_.c * in.e_dot - out.f_hat + in.yd_ddot - config_.eta * hitting_.output(out.s)) /
          out.g_hat;  // (31), (59)
  s_ = out.s;
  pending_ = true;
  last_in_ = in;
  last_in_.measurement = nullptr;  // not kept past the step
  last_y_ = y;
  last_u_ = out.u;
  g_frozen_ = false;
  return out;
}

void AdaptiveSubsystem::adapt(double u_applied, bool limited) {
  if (!pending_) return;
  pending_ = false;
  // A non-finite s or u would poison θ for good; the run is ending as diverged anyway.
  if (!std::isfinite(s_) || !std::isfinite(u_applied)) {
    g_frozen_ = true;
    return;
  }
  g_frozen_ = limited;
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

namespace {

/// The switch point of an end at y: how many consequents lie below it (rules with θ^l < y take
/// the firing of the `below` side, the partition of (24)-(27) read in ascending order of θ).
int switch_point(const RuleVector& theta, std::size_t m, double y) {
  int k = 0;
  for (std::size_t l = 0; l < m; ++l) k += theta[l] < y ? 1 : 0;
  return k;
}

int at_bounds(const RuleVector& a, const RuleVector& b, std::size_t m, double low, double high) {
  int n = 0;
  for (std::size_t l = 0; l < m; ++l) n += (a[l] <= low || a[l] >= high) + (b[l] <= low || b[l] >= high);
  return n;
}

}  // namespace

bool AdaptiveSubsystem::internals(SubsystemInternals& out) const {
  out.kind = InternalsKind::fuzzy;
  out.e = last_in_.e;
  out.e_dot = last_in_.e_dot;
  out.has_s = true;
  out.s = s_;
  out.c = config_.c;
  out.u = last_u_;
  out.type1 = footprint_.type1;
  out.fou = footprint_.fou;
  out.fou_delta = footprint_.type1 ? 0.0 : footprint_.delta;
  const std::array<double, 2> value{last_in_.y, last_in_.y_dot};
  for (std::size_t j = 0; j < 2; ++j) {
    FuzzyInputInternals& in = out.inputs[j];
    in.value = value[j];
    in.sigma = fls_.set(j, 0).sigma();
    for (std::size_t i = 0; i < It2TskFls::kSetsPerInput; ++i) {
      const GaussianIt2Mf& set = fls_.set(j, i);
      const Membership mu = set.membership(value[j]);
      in.centre[i] = set.centre();
      in.lower[i] = mu.lower;
      in.upper[i] = mu.upper;
    }
  }
  constexpr std::size_t n = It2TskFls::kSetsPerInput;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {  // (23): rule 7 i + j
      out.firing_lower[n * i + j] = out.inputs[0].lower[i] * out.inputs[1].lower[j];
      out.firing_upper[n * i + j] = out.inputs[0].upper[i] * out.inputs[1].upper[j];
    }
  }
  // state_ holds θ as this step used it: compute() applied the last adapt()'s step, and the
  // step adapt() recorded since waits for the next compute().
  out.theta_fl = state_.theta_fl;
  out.theta_fr = state_.theta_fr;
  out.theta_gl = state_.theta_gl;
  out.theta_gr = state_.theta_gr;
  const std::size_t m = It2TskFls::kRules;
  out.f = {last_y_[kFl], last_y_[kFr], switch_point(state_.theta_fl, m, last_y_[kFl]),
           switch_point(state_.theta_fr, m, last_y_[kFr]), 0.5 * (last_y_[kFl] + last_y_[kFr])};
  out.g = {last_y_[kGl], last_y_[kGr], switch_point(state_.theta_gl, m, last_y_[kGl]),
           switch_point(state_.theta_gr, m, last_y_[kGr]), 0.5 * (last_y_[kGl] + last_y_[kGr])};
  out.eta = config_.eta;
  out.beta = config_.beta;
  out.t1flc = hitting_.output(s_);
  out.hitting_term = config_.eta * out.t1flc;
  out.g_frozen = g_frozen_;
  out.theta_g_at_bound =
      at_bounds(state_.theta_gl, state_.theta_gr, m, config_.theta_g_bounds[0], config_.theta_g_bounds[1]);
  out.theta_f_at_bound =
      at_bounds(state_.theta_fl, state_.theta_fr, m, -config_.theta_f_bound, config_.theta_f_bound);
  out.n_terms = 0;
  return true;
}

}  // namespace octosim::control
