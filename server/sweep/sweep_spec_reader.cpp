// Reading a sweep spec: its fields, types, distributions and pointers, every error by pointer.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "sweep/sweep_pointer.hpp"
#include "sweep/sweep_spec.hpp"

namespace octosim::sweep {

using nlohmann::json;

namespace {

constexpr double kMaxExactInteger = 9007199254740992.0;  // 2^53

/// A number for a message: a whole number as one ("200000", never "2e+05"), else the shortest
/// text that reads back as it (config::shortest).
std::string num(double x) {
  if (std::floor(x) == x && std::abs(x) < 1e21) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f", x);  // exact: x is a whole number
    return buf;
  }
  return config::shortest(x);
}

/// What a value was, for "must be ..., got ...": a number, a boolean or null as its JSON, a
/// string quoted (cut after 40 characters), an array or an object by what it holds.
std::string got(const json& j) {
  if (j.is_string()) {
    std::string s = j.get<std::string>();
    if (s.size() > 40) s = s.substr(0, 40) + "...";
    return "got \"" + s + "\"";
  }
  if (j.is_number_float()) return "got " + num(j.get<double>());
  if (j.is_number() || j.is_boolean() || j.is_null()) return "got " + j.dump();
  if (j.is_array()) {
    if (j.empty()) return "got an empty array";
    return "got an array of " + std::to_string(j.size()) + (j.size() == 1 ? " value" : " values");
  }
  return j.empty() ? "got an empty object" : "got an object";
}

/// The standard normal CDF.
double phi(double x) {
  return 0.5 * std::erfc(-x / std::sqrt(2.0));
}

/// Reads the spec's fields into a SweepSpec, collecting errors by pointer.
class SpecReader {
 public:
  SpecReader(const SweepLimits& limits, std::vector<FieldError>& errors) : limits_(limits), errors_(errors) {}

  void read(const json& doc, SweepSpec& s) {
    if (!doc.is_object()) return error("", "the sweep spec must be a JSON object, " + got(doc));
    static const std::set<std::string> kKnown = {"name", "base",    "controllers", "grid",      "random",
                                                 "same", "metrics", "success",     "telemetry", "max_cases"};
    for (auto it = doc.begin(); it != doc.end(); ++it)
      if (!kKnown.contains(it.key())) error("/" + escape_pointer_token(it.key()), "unknown field");
    if (auto it = doc.find("name"); it != doc.end()) {
      if (!it->is_string() || it->get_ref<const std::string&>().size() > 200)
        error("/name", "must be a string of at most 200 characters, " + got(*it));
      else
        s.name = it->get<std::string>();
    }
    read_base(doc, s);
    read_controllers(doc, s);
    read_grid(doc, s);
    read_random(doc, s);
    read_same(doc, s);
    read_metrics(doc, s);
    read_success(doc, s);
    read_telemetry(doc, s);
    read_max_cases(doc, s);
    check_overlaps(s);
    if (errors_.empty()) check_case_count(doc, s);
  }

 private:
  void error(std::string pointer, std::string detail) {
    errors_.push_back({std::move(pointer), std::move(detail)});
  }

  void read_base(const json& doc, SweepSpec& s) {
    auto it = doc.find("base");
    if (it == doc.end()) return error("/base", "required: the run config every case starts from");
    if (!it->is_object()) return error("/base", "must be a run config object, " + got(*it));
    if (!it->contains("scenario"))
      return error("/base/scenario", "required: the base run config names its scenario");
    s.base = *it;
  }

  void read_controllers(const json& doc, SweepSpec& s) {
    auto it = doc.find("controllers");
    if (it == doc.end()) return error("/controllers", "required: a list of controllers");
    if (!it->is_array() || it->empty())
      return error("/controllers", "must be a non-empty list of controller types or objects, " + got(*it));
    if (it->size() > kMaxControllers)
      return error("/controllers", "must have at most " + std::to_string(kMaxControllers) +
                                       " controllers, got " + std::to_string(it->size()));
    for (std::size_t i = 0; i < it->size(); ++i) {
      const json& c = (*it)[i];
      if (!c.is_string() && !c.is_object())
        error("/controllers/" + std::to_string(i),
              "must be a controller type (\"pid\") or an object merged into /controller, " + got(c));
    }
    s.controllers.assign(it->begin(), it->end());
  }

  std::optional<std::vector<std::string>> pointer_key(const std::string& key, const std::string& where) {
    std::string why;
    auto tokens = split_pointer(key, why);
    if (!tokens) error(where, why + ", got \"" + key + "\"");
    return tokens;
  }

  void read_grid(const json& doc, SweepSpec& s) {
    auto it = doc.find("grid");
    if (it == doc.end()) return;
    if (!it->is_object())
      return error("/grid", "must be an object: JSON Pointer -> list of values, " + got(*it));
    for (auto g = it->begin(); g != it->end(); ++g) {
      const std::string where = "/grid/" + escape_pointer_token(g.key());
      if (!pointer_key(g.key(), where)) continue;
      if (!g->is_array() || g->empty()) {
        error(where, "must be a non-empty list of values, " + got(*g));
        continue;
      }
      if (g->size() > kMaxGridValues) {
        error(where, "must have at most " + std::to_string(kMaxGridValues) + " values, got " +
                         std::to_string(g->size()));
        continue;
      }
      s.grid.push_back({g.key(), std::vector<json>(g->begin(), g->end())});
    }
  }

  std::optional<double> number(const json& obj, const char* key, const std::string& where, bool required) {
    auto it = obj.find(key);
    if (it == obj.end()) {
      if (required) error(where + "/" + key, "required");
      return std::nullopt;
    }
    if (!it->is_number()) {
      error(where + "/" + key, "must be a number, " + got(*it));
      return std::nullopt;
    }
    return it->get<double>();
  }

  std::optional<double> integer(const json& obj, const char* key, const std::string& where, bool required) {
    auto v = number(obj, key, where, required);
    if (!v) return v;
    if (std::floor(*v) != *v || std::abs(*v) > kMaxExactInteger) {
      error(where + "/" + key, std::string("must be an integer") +
                                   (std::floor(*v) == *v ? " of at most 2^53 in magnitude" : "") + ", got " +
                                   num(*v));
      return std::nullopt;
    }
    return v;
  }

  void read_distribution(const json& d, const std::string& where, Distribution& out) {
    if (!d.is_object()) return error(where, "must be a distribution object {\"dist\": ...}, " + got(d));
    auto dit = d.find("dist");
    if (dit == d.end())
      return error(where + "/dist", "required: uniform, normal, loguniform, integer or choice");
    static const std::map<std::string, Dist> kDists = {{"uniform", Dist::uniform},
                                                       {"normal", Dist::normal},
                                                       {"loguniform", Dist::loguniform},
                                                       {"integer", Dist::integer},
                                                       {"choice", Dist::choice}};
    const auto found = dit->is_string() ? kDists.find(dit->get<std::string>()) : kDists.end();
    if (found == kDists.end())
      return error(
          where + "/dist",
          "must be one of \"uniform\", \"normal\", \"loguniform\", \"integer\", \"choice\", " + got(*dit));
    out.dist = found->second;
    std::set<std::string> allowed = {"dist"};
    switch (out.dist) {
      case Dist::uniform:
      case Dist::loguniform:
      case Dist::integer: {
        allowed.insert({"min", "max"});
        const bool is_int = out.dist == Dist::integer;
        auto lo = is_int ? integer(d, "min", where, true) : number(d, "min", where, true);
        auto hi = is_int ? integer(d, "max", where, true) : number(d, "max", where, true);
        if (!lo || !hi) break;
        out.min = *lo;
        out.max = *hi;
        if (out.dist == Dist::loguniform && !(out.min > 0.0))
          error(where + "/min", "must be > 0 for a loguniform draw, got " + num(out.min));
        else if (out.min > out.max)
          error(where + "/min", "must be <= max (" + num(out.max) + "), got " + num(out.min));
        break;
      }
      case Dist::normal: {
        allowed.insert({"mean", "sd", "min", "max"});
        auto mean = number(d, "mean", where, true);
        auto sd = number(d, "sd", where, true);
        auto lo = number(d, "min", where, false);
        auto hi = number(d, "max", where, false);
        if (sd && !(*sd >= 0.0)) {
          error(where + "/sd", "must be >= 0, got " + num(*sd));
          break;
        }
        if (!mean || !sd) break;
        out.mean = *mean;
        out.sd = *sd;
        out.has_min = lo.has_value();
        out.has_max = hi.has_value();
        out.min = lo.value_or(0.0);
        out.max = hi.value_or(0.0);
        if (lo && hi && *lo > *hi) {
          error(where + "/min", "must be <= max (" + num(*hi) + "), got " + num(*lo));
          break;
        }
        double mass = 1.0;
        if (out.sd > 0.0) {
          const double a = lo ? phi((*lo - out.mean) / out.sd) : 0.0;
          const double b = hi ? phi((*hi - out.mean) / out.sd) : 1.0;
          mass = b - a;
        } else {
          mass = (!lo || out.mean >= *lo) && (!hi || out.mean <= *hi) ? 1.0 : 0.0;
        }
        if (mass < kMinNormalMass)
          error(where + (lo ? "/min" : "/max"),
                "the bounds keep " + num(mass) +
                    " of the normal distribution, less than 0.001: widen them or move the mean");
        break;
      }
      case Dist::choice: {
        allowed.insert("values");
        auto v = d.find("values");
        if (v == d.end()) {
          error(where + "/values", "required: the values to choose from");
          break;
        }
        if (!v->is_array() || v->empty()) {
          error(where + "/values", "must be a non-empty list, " + got(*v));
          break;
        }
        out.values.assign(v->begin(), v->end());
        break;
      }
    }
    for (auto it = d.begin(); it != d.end(); ++it)
      if (!allowed.contains(it.key()))
        error(where + "/" + escape_pointer_token(it.key()),
              std::string("unknown field for a ") + dist_name(out.dist) + " draw");
  }

  void read_random(const json& doc, SweepSpec& s) {
    auto it = doc.find("random");
    if (it == doc.end()) return;
    if (!it->is_object())
      return error("/random", "must be an object {\"n\", \"seed\", \"draws\"}, " + got(*it));
    for (auto k = it->begin(); k != it->end(); ++k)
      if (k.key() != "n" && k.key() != "seed" && k.key() != "draws")
        error("/random/" + escape_pointer_token(k.key()), "unknown field");
    if (auto n = integer(*it, "n", "/random", true)) {
      if (*n < 0)
        error("/random/n", "must be >= 0, got " + num(*n));
      else
        s.n_random = static_cast<std::int64_t>(std::min(*n, 1e15));
    }
    if (auto seed = it->find("seed"); seed != it->end()) {
      if (seed->is_number_unsigned())
        s.seed = seed->get<std::uint64_t>();
      else if (seed->is_number_integer() && seed->get<std::int64_t>() >= 0)
        s.seed = static_cast<std::uint64_t>(seed->get<std::int64_t>());
      else
        error("/random/seed", "must be an integer >= 0, " + got(*seed));
    }
    auto draws = it->find("draws");
    if (draws == it->end()) return;
    if (!draws->is_object())
      return error("/random/draws", "must be an object: JSON Pointer -> distribution, " + got(*draws));
    for (auto d = draws->begin(); d != draws->end(); ++d) {
      const std::string where = "/random/draws/" + escape_pointer_token(d.key());
      if (!pointer_key(d.key(), where)) continue;
      RandomDraw draw{d.key(), {}};
      const std::size_t before = errors_.size();
      read_distribution(*d, where, draw.distribution);
      if (errors_.size() == before) s.draws.push_back(std::move(draw));
    }
    if (!draws->empty() && s.n_random == 0 && it->contains("n") && (*it)["n"] == 0)
      error("/random/n", "must be >= 1 when draws are given, got 0");
  }

  void read_metrics(const json& doc, SweepSpec& s) {
    auto it = doc.find("metrics");
    if (it == doc.end()) {
      s.metrics = default_metrics();
      return;
    }
    if (!it->is_array() || it->empty())
      return error("/metrics", "must be a non-empty list of metric paths such as \"rmse/x\", " + got(*it));
    const auto& known = known_metrics();
    for (std::size_t i = 0; i < it->size(); ++i) {
      const json& m = (*it)[i];
      const std::string where = "/metrics/" + std::to_string(i);
      if (!m.is_string()) {
        error(where, "must be a metric path such as \"rmse/x\", " + got(m));
        continue;
      }
      const std::string name = m.get<std::string>();
      if (std::find(known.begin(), known.end(), name) == known.end()) {
        error(where,
              "unknown metric, " + got(m) +
                  " (a metric of octosim run: rmse/x, max_abs_error/z, max_tilt, estimation/nees_mean, "
                  "fdi/detections, ...)");
        continue;
      }
      if (std::find(s.metrics.begin(), s.metrics.end(), name) != s.metrics.end()) {
        error(where, "is listed twice, " + got(m));
        continue;
      }
      s.metrics.push_back(name);
    }
  }

  void read_success(const json& doc, SweepSpec& s) {
    auto it = doc.find("success");
    if (it == doc.end()) {
      s.success = default_success();
      return;
    }
    if (!it->is_object())
      return error("/success", "must be an object {\"max_abs_error\": {...}}, " + got(*it));
    for (auto k = it->begin(); k != it->end(); ++k)
      if (k.key() != "max_abs_error") error("/success/" + escape_pointer_token(k.key()), "unknown field");
    auto m = it->find("max_abs_error");
    if (m == it->end()) return;
    if (!m->is_object())
      return error("/success/max_abs_error", "must be an object: axis -> threshold, " + got(*m));
    for (auto a = m->begin(); a != m->end(); ++a) {
      const std::string where = "/success/max_abs_error/" + escape_pointer_token(a.key());
      int axis = -1;
      for (int i = 0; i < sim::kMetricAxes; ++i)
        if (a.key() == sim::kMetricAxisNames[i]) axis = i;
      if (axis < 0) {
        error(where, "unknown axis (x, y, z, psi, phi, theta)");
        continue;
      }
      if (!a->is_number() || !(a->get<double>() >= 0.0)) {
        error(where, "must be a number >= 0, " + got(*a));
        continue;
      }
      s.success.max_abs_error[static_cast<std::size_t>(axis)] = a->get<double>();
    }
  }

  void read_telemetry(const json& doc, SweepSpec& s) {
    auto it = doc.find("telemetry");
    if (it == doc.end()) return;
    if (it->is_string()) {
      if (*it == "none") return;
      if (*it == "failures") {
        s.telemetry.keep = TelemetryKeep::failures;
        return;
      }
    } else if (it->is_object()) {
      for (auto k = it->begin(); k != it->end(); ++k)
        if (k.key() != "every") error("/telemetry/" + escape_pointer_token(k.key()), "unknown field");
      if (auto n = integer(*it, "every", "/telemetry", true)) {
        if (*n < 1 || *n > 1e6)
          error("/telemetry/every", "must be in [1, 1000000], got " + num(*n));
        else
          s.telemetry = {TelemetryKeep::every, static_cast<int>(*n)};
      }
      return;
    }
    error("/telemetry", "must be \"none\", \"failures\" or {\"every\": N}, " + got(*it));
  }

  void read_max_cases(const json& doc, SweepSpec& s) {
    auto it = doc.find("max_cases");
    if (it == doc.end()) {
      s.max_cases = std::min(kDefaultMaxCases, limits_.hard_max_cases);
      return;
    }
    auto n = integer(doc, "max_cases", "", true);
    if (!n) return;
    if (*n < 1 || *n > static_cast<double>(limits_.hard_max_cases))
      return error("/max_cases", "must be in [1, " + std::to_string(limits_.hard_max_cases) +
                                     "] (the hard cap), got " + num(*n));
    s.max_cases = static_cast<std::int64_t>(*n);
  }

  /// A pointer set twice, or a field and something inside it, cannot both be set by a case.
  void read_same(const json& doc, SweepSpec& s) {
    auto it = doc.find("same");
    if (it == doc.end()) return;
    if (!it->is_object())
      return error("/same",
                   "must be an object: JSON Pointer -> the grid's or the draws' pointer, " + got(*it));
    for (auto e = it->begin(); e != it->end(); ++e) {
      const std::string where = "/same/" + escape_pointer_token(e.key());
      if (!pointer_key(e.key(), where)) continue;
      if (!e->is_string()) {
        error(where, "must be a pointer of the grid or of the draws, " + got(*e));
        continue;
      }
      const std::string& src = e->get_ref<const std::string&>();
      const bool known =
          std::any_of(s.grid.begin(), s.grid.end(), [&](const GridAxis& g) { return g.pointer == src; }) ||
          std::any_of(s.draws.begin(), s.draws.end(), [&](const RandomDraw& d) { return d.pointer == src; });
      if (!known) {
        error(where, "must be a pointer of the grid or of the draws, got \"" + src + "\"");
        continue;
      }
      s.same.push_back({e.key(), src});
    }
  }

  void check_overlaps(const SweepSpec& s) {
    std::vector<std::pair<std::string, std::string>> all;  // run pointer, spec pointer
    for (const auto& g : s.grid) all.emplace_back(g.pointer, "/grid/" + escape_pointer_token(g.pointer));
    for (const auto& d : s.draws)
      all.emplace_back(d.pointer, "/random/draws/" + escape_pointer_token(d.pointer));
    for (const auto& m : s.same) all.emplace_back(m.pointer, "/same/" + escape_pointer_token(m.pointer));
    for (std::size_t i = 0; i < all.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (under(all[i].first, all[j].first) || under(all[j].first, all[i].first))
          error(all[i].second, "overlaps " + all[j].second + ": a case sets each field once");
  }

  void check_case_count(const json& doc, const SweepSpec& s) {
    double grid = 1.0;
    for (const auto& g : s.grid) grid *= static_cast<double>(g.values.size());
    const double random = s.n_random > 0 ? static_cast<double>(s.n_random) : 1.0;
    const double cases = grid * random;
    if (cases <= static_cast<double>(s.max_cases)) return;
    const std::string where = s.n_random > 0 || s.grid.empty() ? "/random/n" : "/grid";
    (void)doc;
    error(where, "the sweep has " + num(cases) + " cases (grid " + num(grid) + " x random " + num(random) +
                     "), more than max_cases (" + std::to_string(s.max_cases) + ")");
  }

  const SweepLimits& limits_;
  std::vector<FieldError>& errors_;
};

}  // namespace

SpecParse parse_sweep_spec(const json& doc, const SweepLimits& limits) {
  SpecParse out;
  SweepSpec spec;
  SpecReader(limits, out.errors).read(doc, spec);
  if (out.errors.empty()) out.spec = std::move(spec);
  return out;
}

}  // namespace octosim::sweep
