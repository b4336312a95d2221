#include "engine/internals_json.hpp"

#include <cmath>
#include <string>

namespace octosim::engine {

using nlohmann::json;

namespace {

json num(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

template <std::size_t N>
json nums(const std::array<double, N>& a, std::size_t n = N) {
  json out = json::array();
  for (std::size_t i = 0; i < n; ++i) out.push_back(num(a[i]));
  return out;
}

const char* controller_name(control::ControllerType t) {
  switch (t) {
    case control::ControllerType::it2_adaptive:
      return "it2_adaptive";
    case control::ControllerType::t1_adaptive:
      return "t1_adaptive";
    case control::ControllerType::smc:
      return "smc";
    case control::ControllerType::pid:
      return "pid";
  }
  return "unknown";
}

const char* fou_name(const control::SubsystemInternals& in) {
  if (in.type1) return "type1";
  switch (in.fou) {
    case control::Fou::scaled:
      return "scaled";
    case control::Fou::uncertain_sigma:
      return "uncertain_sigma";
    case control::Fou::uncertain_mean:
      return "uncertain_mean";
  }
  return "scaled";
}

/// The units of a subsystem's state and rate.
struct Units {
  const char* state;
  const char* rate;
};
Units units(control::Axis a) {
  switch (a) {
    case control::Axis::x:
    case control::Axis::y:
    case control::Axis::z:
      return {"m", "m/s"};
    default:
      return {"rad", "rad/s"};
  }
}

json reduced(const control::TypeReducedInternals& r) {
  return {{"yl", num(r.yl)}, {"yr", num(r.yr)}, {"kl", r.kl}, {"kr", r.kr}, {"value", num(r.value)}};
}

}  // namespace

json internals_to_json(const InternalsSnapshot& snap) {
  const control::SubsystemInternals& in = snap.in;
  const std::string axis = control::kAxisNames[control::idx(in.axis)];
  json out = {{"axis", axis},
              {"controller", controller_name(snap.controller)},
              {"t", num(snap.t)},
              {"step", snap.step},
              {"e", num(in.e)},
              {"e_dot", num(in.e_dot)},
              {"s", in.has_s ? num(in.s) : json(nullptr)},
              {"c", in.has_s ? num(in.c) : json(nullptr)},
              {"u", num(in.u)}};
  if (in.kind == control::InternalsKind::fuzzy) {
    out["fou"] = {{"kind", fou_name(in)}, {"delta", num(in.fou_delta)}};
    const Units u = units(in.axis);
    const std::array<std::string, 2> names{axis, axis + "_dot"};
    const std::array<const char*, 2> unit{u.state, u.rate};
    json inputs = json::array();
    for (std::size_t j = 0; j < 2; ++j) {
      const control::FuzzyInputInternals& fi = in.inputs[j];
      inputs.push_back({{"name", names[j]},
                        {"unit", unit[j]},
                        {"value", num(fi.value)},
                        {"centers", nums(fi.centre)},
                        {"sigma", num(fi.sigma)},
                        {"grades", {{"lower", nums(fi.lower)}, {"upper", nums(fi.upper)}}}});
    }
    out["inputs"] = std::move(inputs);
    constexpr std::size_t m = control::SubsystemInternals::kRules;
    out["firing"] = {{"lower", nums(in.firing_lower, m)}, {"upper", nums(in.firing_upper, m)}};
    out["theta_F"] = {{"left", nums(in.theta_fl, m)}, {"right", nums(in.theta_fr, m)}};
    out["theta_g"] = {{"left", nums(in.theta_gl, m)}, {"right", nums(in.theta_gr, m)}};
    out["type_reduced"] = {{"F", reduced(in.f)}, {"g", reduced(in.g)}};
    out["hitting"] = {{"eta", num(in.eta)},
                      {"beta", num(in.beta)},
                      {"t1flc", num(in.t1flc)},
                      {"term", num(in.hitting_term)}};
    out["projection"] = {{"g_frozen", in.g_frozen},
                         {"theta_g_at_bound", in.theta_g_at_bound},
                         {"theta_F_at_bound", in.theta_f_at_bound}};
  } else {
    json terms = json::object();
    for (std::size_t i = 0; i < in.n_terms; ++i) terms[in.terms[i].name] = num(in.terms[i].value);
    out["terms"] = std::move(terms);
  }
  return out;
}

}  // namespace octosim::engine
