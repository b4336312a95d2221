#include "engine/verdict_reason.hpp"

#include "config/run_config_json.hpp"

namespace octosim::engine {

namespace {
std::string fmt(double x) {
  return config::shortest(x);
}
const std::string kJudged = ", judged on the true plant";
}  // namespace

std::string verdict_sentence(const sim::VerdictMetrics& v) {
  switch (v.cause) {
    case sim::VerdictCause::none:
      return "";
    case sim::VerdictCause::infeasible:
      return "infeasible: from t = " + fmt(*v.infeasible_at) + " s the rotors left give at most " +
             fmt(*v.capacity_at_infeasible) + " x the wrench the reference needs (thrust margin " +
             fmt(*v.margin_at_infeasible) + " N)" + kJudged;
    case sim::VerdictCause::saturated:
      return "saturated: feasible throughout (smallest thrust margin " + fmt(v.min_margin) +
             " N at t = " + fmt(v.min_margin_at) + " s), but a rotor sat at a limit for " +
             fmt(v.longest_saturation) + " s without a break (" + fmt(sim::kSaturatedFor) +
             " s reached at t = " + fmt(*v.saturated_at) + " s)" + kJudged;
    case sim::VerdictCause::grounded:
      return "grounded: feasible throughout (smallest thrust margin " + fmt(v.min_margin) +
             " N) and no rotor at a limit for " + fmt(sim::kSaturatedFor) + " s" + kJudged;
    case sim::VerdictCause::unstable:
      return "unstable: feasible throughout (smallest thrust margin " + fmt(v.min_margin) +
             " N at t = " + fmt(v.min_margin_at) + " s), a rotor at a limit at most " +
             fmt(v.longest_saturation) + " s in a row" + kJudged;
  }
  return "";
}

std::string infeasible_detail(const sim::Feasibility& f) {
  return "the rotors left give at most " + fmt(f.capacity) +
         " x the wrench the reference needs: thrust margin " + fmt(f.margin()) + " N of " + fmt(f.needed) +
         " N needed" + kJudged;
}

}  // namespace octosim::engine
