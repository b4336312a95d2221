#include "engine/verdict_reason.hpp"

#include <cmath>
#include <cstdio>

#include "config/run_config_json.hpp"

namespace octosim::engine {

namespace {
// A sentence is for a person: four significant figures (the metrics keep every digit), and a
// margin with nothing needed said in words instead of a NaN or an infinity.
std::string fmt(double x) {
  if (!std::isfinite(x)) return x > 0 ? "unbounded" : x < 0 ? "-unbounded" : "undefined";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}
// Times are step counts × dt: rounded to the microsecond, not to four figures.
std::string secs(double t) {
  return config::shortest(std::round(t * 1e6) / 1e6);
}
const std::string kJudged = ", judged on the true plant";

std::string smallest_margin(const sim::VerdictMetrics& v, bool when = true) {
  if (!std::isfinite(v.min_margin)) return "the reference needed no thrust";
  return "smallest thrust margin " + fmt(v.min_margin) + " N" +
         (when ? " at t = " + secs(v.min_margin_at) + " s" : "");
}
}  // namespace

std::string verdict_sentence(const sim::VerdictMetrics& v) {
  switch (v.cause) {
    case sim::VerdictCause::none:
      return "";
    case sim::VerdictCause::infeasible:
      return "infeasible: from t = " + secs(*v.infeasible_at) + " s the rotors left give at most " +
             fmt(*v.capacity_at_infeasible) + " x the wrench the reference needs (thrust margin " +
             fmt(*v.margin_at_infeasible) + " N)" + kJudged;
    case sim::VerdictCause::saturated:
      return "saturated: feasible throughout (" + smallest_margin(v) + "), but a rotor sat at a limit for " +
             secs(v.longest_saturation) + " s without a break (" + secs(sim::kSaturatedFor) +
             " s reached at t = " + secs(*v.saturated_at) + " s)" + kJudged;
    case sim::VerdictCause::grounded:
      return "grounded: feasible throughout (" + smallest_margin(v, false) +
             ") and no rotor at a limit for " + secs(sim::kSaturatedFor) + " s" + kJudged;
    case sim::VerdictCause::unstable:
      return "unstable: feasible throughout (" + smallest_margin(v) + "), a rotor at a limit at most " +
             secs(v.longest_saturation) + " s in a row" + kJudged;
  }
  return "";
}

std::string infeasible_detail(const sim::Feasibility& f) {
  return "the rotors left give at most " + fmt(f.capacity) +
         " x the wrench the reference needs: thrust margin " + fmt(f.margin()) + " N of " + fmt(f.needed) +
         " N needed" + kJudged;
}

}  // namespace octosim::engine
