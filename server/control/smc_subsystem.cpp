#include "control/smc_subsystem.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "control/boundary_layer.hpp"
#include "control/nominal_model.hpp"
#include "control/subsystem_internals.hpp"

namespace octosim::control {

SmcSubsystem::SmcSubsystem(Axis axis, const SmcAxisConfig& config, Switching switching, const Prior& prior)
    : axis_(axis), config_(config), switching_(switching), prior_(prior) {
  if (!(config.c > 0.0) || !(config.k >= 0.0) || !(config.beta > 0.0) || !std::isfinite(config.c) ||
      !std::isfinite(config.k) || !std::isfinite(config.beta)) {
    throw std::invalid_argument("SmcSubsystem: need c > 0, k >= 0, beta > 0");
  }
}

SubsystemOutput SmcSubsystem::compute(const SubsystemInput& in) {
  const NominalTerms nominal = nominal_terms(axis_, *in.measurement, in.u3, prior_);
  SubsystemOutput out;
  out.s = in.e_dot + config_.c * in.e;
  const double sw = switching_ == Switching::sat ? boundary_layer(out.s, config_.beta)
                                                 : (out.s > 0.0 ? 1.0 : (out.s < 0.0 ? -1.0 : 0.0));
  out.f_hat = nominal.f;
  out.g_hat = nominal.g;
  out.u = (-config_.c * in.e_dot - nominal.f + in.yd_ddot - config_.k * sw) / nominal.g;
  e_ = in.e;
  e_dot_ = in.e_dot;
  yd_ddot_ = in.yd_ddot;
  sw_ = sw;
  last_ = out;
  return out;
}

bool SmcSubsystem::internals(SubsystemInternals& out) const {
  out.kind = InternalsKind::smc;
  out.e = e_;
  out.e_dot = e_dot_;
  out.has_s = true;
  out.s = last_.s;
  out.c = config_.c;
  out.u = last_.u;
  out.n_terms = 0;
  out.add_term("F_nom", last_.f_hat);
  out.add_term("g_nom", last_.g_hat);
  out.add_term("yd_ddot", yd_ddot_);
  out.add_term("k", config_.k);
  out.add_term("beta", config_.beta);
  out.add_term("switch", sw_);
  out.add_term("switching_term", config_.k * sw_);
  return true;
}

}  // namespace octosim::control
