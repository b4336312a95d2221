#include "sweep/sweep_spec.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "engine/run_report.hpp"
#include "store/run_repository.hpp"
#include "sweep/counter_rng.hpp"

namespace octosim::sweep {

using nlohmann::json;

namespace {

constexpr double kMaxExactInteger = 9007199254740992.0;  // 2^53
constexpr std::uint64_t kFlightSeedStream = stream_of("flight seed");

std::string got(const json& j) {
  if (j.is_string()) {
    std::string s = j.get<std::string>();
    if (s.size() > 40) s = s.substr(0, 40) + "...";
    return "got \"" + s + "\"";
  }
  if (j.is_number()) return "got " + config::shortest(j.get<double>());
  return std::string("got ") + j.type_name();
}

/// "/a/b" -> {"a", "b"}; nullopt (with why) for text that is not an RFC 6901 pointer to a field.
std::optional<std::vector<std::string>> split_pointer(const std::string& p, std::string& why) {
  if (p.empty() || p[0] != '/') {
    why = "must be a JSON Pointer into the run config, starting with \"/\"";
    return std::nullopt;
  }
  std::vector<std::string> tokens;
  std::string cur;
  for (std::size_t i = 1; i <= p.size(); ++i) {
    if (i == p.size() || p[i] == '/') {
      if (cur.empty()) {
        why = "has an empty step (\"//\" or a trailing \"/\")";
        return std::nullopt;
      }
      tokens.push_back(std::move(cur));
      cur.clear();
      continue;
    }
    if (p[i] == '~') {
      if (i + 1 < p.size() && (p[i + 1] == '0' || p[i + 1] == '1')) {
        cur += p[i + 1] == '0' ? '~' : '/';
        ++i;
        continue;
      }
      why = "has a \"~\" that is not \"~0\" or \"~1\"";
      return std::nullopt;
    }
    cur += p[i];
  }
  return tokens;
}

/// A list index token: digits without a leading zero.
std::optional<std::size_t> list_index(const std::string& t) {
  if (t.empty() || t.size() > 9 || (t.size() > 1 && t[0] == '0')) return std::nullopt;
  std::size_t v = 0;
  for (char ch : t) {
    if (ch < '0' || ch > '9') return std::nullopt;
    v = v * 10 + static_cast<std::size_t>(ch - '0');
  }
  return v;
}

std::string join_pointer(const std::vector<std::string>& tokens, std::size_t n) {
  std::string out;
  for (std::size_t i = 0; i < n; ++i) out += "/" + escape_pointer_token(tokens[i]);
  return out;
}

/// Sets `value` at `tokens` in `doc` (a run config document as given). Missing objects are
/// created (the parser merges them with the preset); a missing list is copied from `expanded`
/// (the same config normalised) first, since a list replaces the preset's whole.
std::optional<FieldError> set_at(json& doc, const json* expanded, const std::vector<std::string>& tokens,
                                 const json& value) {
  json* node = &doc;
  const json* norm = expanded;
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    const std::string& tok = tokens[i];
    const bool last = i + 1 == tokens.size();
    if (node->is_null()) *node = json::object();
    if (node->is_object()) {
      const json* next_norm = nullptr;
      if (norm && norm->is_object())
        if (auto it = norm->find(tok); it != norm->end()) next_norm = &*it;
      if (last) {
        (*node)[tok] = value;
        return std::nullopt;
      }
      if (!node->contains(tok)) {
        if (next_norm && next_norm->is_array())
          (*node)[tok] = *next_norm;
        else
          (*node)[tok] = json::object();
      }
      node = &(*node)[tok];
      norm = next_norm;
    } else if (node->is_array()) {
      const auto idx = list_index(tok);
      const std::string here = join_pointer(tokens, i);
      if (!idx) return FieldError{here, "is a list: \"" + tok + "\" is not an index (0, 1, ...)"};
      if (*idx >= node->size())
        return FieldError{here, "has " + std::to_string(node->size()) + " items: there is no item " + tok +
                                    " to set (give the list in base)"};
      if (last) {
        (*node)[*idx] = value;
        return std::nullopt;
      }
      norm = norm && norm->is_array() && *idx < norm->size() ? &(*norm)[*idx] : nullptr;
      node = &(*node)[*idx];
    } else {
      return FieldError{join_pointer(tokens, i),
                        std::string("is a ") + node->type_name() + ": it has no field \"" + tok + "\""};
    }
  }
  return std::nullopt;
}

bool under(const std::string& e, const std::string& p) {
  return e == p || (e.size() > p.size() && e.compare(0, p.size(), p) == 0 && e[p.size()] == '/');
}

void collect_metric_paths(const json& j, const std::string& prefix, std::vector<std::string>& out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string p = prefix.empty() ? it.key() : prefix + "/" + it.key();
    if (it->is_object())
      collect_metric_paths(*it, p, out);
    else if (it->is_number() || it->is_null())
      out.push_back(p);
  }
}

const char* dist_name(Dist d) {
  switch (d) {
    case Dist::uniform:
      return "uniform";
    case Dist::normal:
      return "normal";
    case Dist::loguniform:
      return "loguniform";
    case Dist::integer:
      return "integer";
    case Dist::choice:
      return "choice";
  }
  return "uniform";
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
        error(where, "must have at most " + std::to_string(kMaxGridValues) + " values");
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
      error(where + "/" + key, "must be an integer, got " + config::shortest(*v));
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
          error(where + "/min", "must be > 0 for a loguniform draw, got " + config::shortest(out.min));
        else if (out.min > out.max)
          error(where + "/min",
                "must be <= max (" + config::shortest(out.max) + "), got " + config::shortest(out.min));
        break;
      }
      case Dist::normal: {
        allowed.insert({"mean", "sd", "min", "max"});
        auto mean = number(d, "mean", where, true);
        auto sd = number(d, "sd", where, true);
        auto lo = number(d, "min", where, false);
        auto hi = number(d, "max", where, false);
        if (sd && !(*sd >= 0.0)) {
          error(where + "/sd", "must be >= 0, got " + config::shortest(*sd));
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
          error(where + "/min",
                "must be <= max (" + config::shortest(*hi) + "), got " + config::shortest(*lo));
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
                "the bounds keep " + config::shortest(mass) +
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
        error("/random/n", "must be >= 0, got " + config::shortest(*n));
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
        error(where, "unknown metric, " + got(m) +
                         " (a metric of octosim run: rmse/x, max_abs_error/z, max_tilt, chattering, ...)");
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
          error("/telemetry/every", "must be in [1, 1000000], got " + config::shortest(*n));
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
                                     "] (the hard cap), got " + config::shortest(*n));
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
    error(where, "the sweep has " + config::shortest(cases) + " cases (grid " + config::shortest(grid) +
                     " x random " + config::shortest(random) + "), more than max_cases (" +
                     std::to_string(s.max_cases) + ")");
  }

  const SweepLimits& limits_;
  std::vector<FieldError>& errors_;
};

json distribution_json(const Distribution& d) {
  json o = {{"dist", dist_name(d.dist)}};
  switch (d.dist) {
    case Dist::uniform:
    case Dist::loguniform:
      o["min"] = d.min;
      o["max"] = d.max;
      break;
    case Dist::integer:
      o["min"] = static_cast<std::int64_t>(d.min);
      o["max"] = static_cast<std::int64_t>(d.max);
      break;
    case Dist::normal:
      o["mean"] = d.mean;
      o["sd"] = d.sd;
      if (d.has_min) o["min"] = d.min;
      if (d.has_max) o["max"] = d.max;
      break;
    case Dist::choice:
      o["values"] = d.values;
      break;
  }
  return o;
}

}  // namespace

const std::vector<std::string>& default_metrics() {
  static const std::vector<std::string> m = {
      "rmse/x",          "rmse/y",          "rmse/z",   "rmse/psi",   "max_abs_error/x",
      "max_abs_error/y", "max_abs_error/z", "max_tilt", "chattering", "saturation_fraction",
      "effort"};
  return m;
}

SuccessRule default_success() {
  SuccessRule r;
  r.max_abs_error[sim::kMx] = 0.1;
  r.max_abs_error[sim::kMy] = 0.1;
  r.max_abs_error[sim::kMz] = 0.1;
  return r;
}

const std::vector<std::string>& known_metrics() {
  static const std::vector<std::string> m = [] {
    std::vector<std::string> out;
    collect_metric_paths(engine::metrics_to_json(sim::Metrics{}), "", out);
    return out;
  }();
  return m;
}

std::optional<double> metric_value(const json& metrics, std::string_view path) {
  const json* node = &metrics;
  std::size_t start = 0;
  while (true) {
    const std::size_t slash = path.find('/', start);
    const std::string key(
        path.substr(start, slash == std::string_view::npos ? std::string_view::npos : slash - start));
    if (!node->is_object()) return std::nullopt;
    auto it = node->find(key);
    if (it == node->end()) return std::nullopt;
    node = &*it;
    if (slash == std::string_view::npos) break;
    start = slash + 1;
  }
  if (!node->is_number()) return std::nullopt;
  return node->get<double>();
}

SpecParse parse_sweep_spec(const json& doc, const SweepLimits& limits) {
  SpecParse out;
  SweepSpec spec;
  SpecReader(limits, out.errors).read(doc, spec);
  if (out.errors.empty()) out.spec = std::move(spec);
  return out;
}

json to_json(const SweepSpec& s) {
  json grid = json::object();
  for (const auto& g : s.grid) grid[g.pointer] = g.values;
  json draws = json::object();
  for (const auto& d : s.draws) draws[d.pointer] = distribution_json(d.distribution);
  json mae = json::object();
  for (int i = 0; i < sim::kMetricAxes; ++i)
    if (const auto& t = s.success.max_abs_error[static_cast<std::size_t>(i)])
      mae[sim::kMetricAxisNames[i]] = *t;
  json telemetry = "none";
  if (s.telemetry.keep == TelemetryKeep::failures) telemetry = "failures";
  if (s.telemetry.keep == TelemetryKeep::every) telemetry = {{"every", s.telemetry.every}};
  json out = {{"name", s.name},
              {"base", s.base},
              {"controllers", s.controllers},
              {"grid", grid},
              {"random", {{"n", s.n_random}, {"seed", s.seed}, {"draws", draws}}},
              {"metrics", s.metrics},
              {"success", {{"max_abs_error", mae}}},
              {"telemetry", telemetry},
              {"max_cases", s.max_cases}};
  // Only when given: the spec hash of a sweep without it stays what it was before "same" was.
  if (!s.same.empty()) {
    json same = json::object();
    for (const auto& m : s.same) same[m.pointer] = m.source;
    out["same"] = std::move(same);
  }
  return out;
}

std::string spec_hash(const SweepSpec& spec) {
  return store::config_hash(to_json(spec));
}

// --- SweepPlan -----------------------------------------------------------------------------------

PlanResult SweepPlan::make(SweepSpec spec, const SweepLimits& limits) {
  PlanResult result;
  SweepPlan p;
  p.spec_ = std::move(spec);
  p.hash_ = spec_hash(p.spec_);
  const SweepSpec& s = p.spec_;
  p.grid_strides_.assign(s.grid.size(), 1);
  for (std::size_t i = s.grid.size(); i-- > 0;) {
    p.grid_strides_[i] = p.grid_size_;
    p.grid_size_ *= static_cast<std::int64_t>(s.grid[i].values.size());
  }
  std::string why;
  for (const auto& g : s.grid) {
    p.grid_tokens_.push_back(split_pointer(g.pointer, why).value_or(std::vector<std::string>{}));
    p.param_pointers_.push_back(g.pointer);
  }
  for (const auto& d : s.draws) {
    p.draw_tokens_.push_back(split_pointer(d.pointer, why).value_or(std::vector<std::string>{}));
    p.draw_streams_.push_back(stream_of(d.pointer));
    p.param_pointers_.push_back(d.pointer);
  }
  for (const auto& m : s.same) {
    p.same_tokens_.push_back(split_pointer(m.pointer, why).value_or(std::vector<std::string>{}));
    std::pair<bool, std::size_t> src{false, 0};
    for (std::size_t i = 0; i < s.grid.size(); ++i)
      if (s.grid[i].pointer == m.source) src = {true, i};
    for (std::size_t j = 0; j < s.draws.size(); ++j)
      if (s.draws[j].pointer == m.source) src = {false, j};
    p.same_sources_.push_back(src);
  }

  // Each controller's base: base + controller, parsed once.
  for (std::size_t c = 0; c < s.controllers.size(); ++c) {
    json doc = s.base;
    json& ctrl = doc["controller"];
    if (ctrl.is_null()) ctrl = json::object();
    if (ctrl.is_object()) {
      if (s.controllers[c].is_string())
        ctrl["type"] = s.controllers[c];
      else
        ctrl.merge_patch(s.controllers[c]);
    }
    p.bases_.push_back(doc);
    const config::ParseResult pr = config::parse_run_config(doc);
    if (!pr.ok()) {
      for (const auto& e : pr.errors)
        result.errors.push_back({p.spec_pointer(static_cast<int>(c), e.pointer, e.detail, -1),
                                 "controller " + std::to_string(c) + ": " + e.message()});
      p.expanded_.push_back(json::object());
      p.labels_.push_back("controller" + std::to_string(c));
      continue;
    }
    p.expanded_.push_back(config::to_json(*pr.config));
    p.labels_.push_back(p.expanded_.back()["controller"]["type"].get<std::string>());
  }
  if (!result.errors.empty()) return result;
  const std::vector<std::string> types = p.labels_;
  for (std::size_t c = 0; c < types.size(); ++c)
    if (std::count(types.begin(), types.end(), types[c]) > 1) p.labels_[c] += "#" + std::to_string(c);

  if (limits.validate_cases) {
    std::set<std::string> seen;
    bool stopped = false;
    for (std::int64_t k = 0; k < p.n_cases() && !stopped; ++k)
      for (int c = 0; c < p.n_controllers() && !stopped; ++c) {
        std::vector<FieldError> errs;
        json doc;
        if (auto e = p.flight_document(k, c, doc)) {
          errs.push_back(*e);
        } else {
          config::ParseResult pr = config::parse_run_config(doc);
          if (!pr.ok()) errs = std::move(pr.errors);
        }
        for (const auto& e : errs) {
          const std::string where = p.spec_pointer(c, e.pointer, e.detail, k);
          if (!seen.insert(where + "\n" + e.pointer + "\n" + e.detail).second) continue;
          if (result.errors.size() >= limits.max_errors) {
            result.errors.push_back({"", "more errors not shown (the first " +
                                             std::to_string(limits.max_errors) + " are above)"});
            stopped = true;
            break;
          }
          result.errors.push_back({where, "case " + std::to_string(k) + ", controller " + std::to_string(c) +
                                              " (" + p.labels_[static_cast<std::size_t>(c)] +
                                              "): " + e.message()});
        }
      }
    if (!result.errors.empty()) return result;
  }
  result.plan = std::move(p);
  return result;
}

std::size_t SweepPlan::grid_index(std::int64_t k, std::size_t axis) const {
  const std::int64_t g = k / random_size();
  return static_cast<std::size_t>((g / grid_strides_[axis]) %
                                  static_cast<std::int64_t>(spec_.grid[axis].values.size()));
}

json SweepPlan::draw_value(std::size_t j, std::int64_t r) const {
  const Distribution& d = spec_.draws[j].distribution;
  const std::uint64_t seed = spec_.seed, stream = draw_streams_[j];
  const auto counter = static_cast<std::uint64_t>(r);
  const double u = counter_uniform(seed, counter, stream, 0);
  switch (d.dist) {
    case Dist::uniform:
      return std::clamp(d.min + (d.max - d.min) * u, d.min, d.max);
    case Dist::loguniform: {
      const double lo = std::log(d.min), hi = std::log(d.max);
      return std::clamp(std::exp(lo + (hi - lo) * u), d.min, d.max);
    }
    case Dist::integer: {
      const double span = d.max - d.min + 1.0;
      const double idx = std::min(std::floor(u * span), span - 1.0);
      return static_cast<std::int64_t>(d.min + idx);
    }
    case Dist::choice: {
      const auto n = d.values.size();
      const auto idx = std::min(static_cast<std::size_t>(u * static_cast<double>(n)), n - 1);
      return d.values[idx];
    }
    case Dist::normal: {
      double x = d.mean;
      for (int i = 0; i < kMaxNormalAttempts; ++i) {
        x = d.mean + d.sd * counter_normal(seed, counter, stream, static_cast<std::uint64_t>(i));
        if ((!d.has_min || x >= d.min) && (!d.has_max || x <= d.max)) return x;
      }
      if (d.has_min) x = std::max(x, d.min);
      if (d.has_max) x = std::min(x, d.max);
      return x;
    }
  }
  return nullptr;
}

json SweepPlan::params(std::int64_t k) const {
  json out = json::object();
  for (std::size_t i = 0; i < spec_.grid.size(); ++i)
    out[spec_.grid[i].pointer] = spec_.grid[i].values[grid_index(k, i)];
  const std::int64_t r = k % random_size();
  for (std::size_t j = 0; j < spec_.draws.size(); ++j) out[spec_.draws[j].pointer] = draw_value(j, r);
  return out;
}

std::uint64_t SweepPlan::flight_seed(std::int64_t k) const {
  const auto r = static_cast<std::uint64_t>(k % random_size());
  return counter_bits(spec_.seed, r, kFlightSeedStream, 0) >> 11;  // < 2^53: the seed field's range
}

std::optional<FieldError> SweepPlan::flight_document(std::int64_t k, int c, json& out) const {
  const auto ci = static_cast<std::size_t>(c);
  out = bases_[ci];
  out["seed"] = flight_seed(k);
  if (spec_.telemetry.keep == TelemetryKeep::every) out["record_every"] = spec_.telemetry.every;
  const json* expanded = &expanded_[ci];
  for (std::size_t i = 0; i < spec_.grid.size(); ++i)
    if (auto e = set_at(out, expanded, grid_tokens_[i], spec_.grid[i].values[grid_index(k, i)])) return e;
  const std::int64_t r = k % random_size();
  for (std::size_t j = 0; j < spec_.draws.size(); ++j)
    if (auto e = set_at(out, expanded, draw_tokens_[j], draw_value(j, r))) return e;
  for (std::size_t m = 0; m < spec_.same.size(); ++m) {
    const auto [grid, i] = same_sources_[m];
    const json value = grid ? spec_.grid[i].values[grid_index(k, i)] : draw_value(i, r);
    if (auto e = set_at(out, expanded, same_tokens_[m], value)) return e;
  }
  return std::nullopt;
}

config::ParseResult SweepPlan::flight_config(std::int64_t k, int c) const {
  json doc;
  if (auto e = flight_document(k, c, doc)) {
    config::ParseResult r;
    r.errors.push_back(*e);
    return r;
  }
  return config::parse_run_config(doc);
}

std::string SweepPlan::spec_pointer(int c, const std::string& e, std::string_view detail,
                                    std::int64_t k) const {
  for (const auto& d : spec_.draws)
    if (under(e, d.pointer) || under(d.pointer, e)) return "/random/draws/" + escape_pointer_token(d.pointer);
  for (const auto& m : spec_.same)
    if (under(e, m.pointer) || under(m.pointer, e)) return "/same/" + escape_pointer_token(m.pointer);
  for (std::size_t i = 0; i < spec_.grid.size(); ++i) {
    const std::string& p = spec_.grid[i].pointer;
    const std::string key = "/grid/" + escape_pointer_token(p);
    if (under(p, e) && e != p) return key;
    if (!under(e, p)) continue;
    if (k < 0 || detail == "unknown field") return key;
    return key + "/" + std::to_string(grid_index(k, i)) + e.substr(p.size());
  }
  if (e == "/record_every" && spec_.telemetry.keep == TelemetryKeep::every) return "/telemetry/every";
  if (c >= 0 && static_cast<std::size_t>(c) < spec_.controllers.size() && under(e, "/controller")) {
    const json& patch = spec_.controllers[static_cast<std::size_t>(c)];
    const std::string where = "/controllers/" + std::to_string(c);
    const std::string rel = e.substr(std::string("/controller").size());
    if (patch.is_string() && (rel.empty() || rel == "/type")) return where;
    if (patch.is_object()) {
      if (rel.empty()) return where;
      try {
        if (patch.contains(json::json_pointer(rel))) return where + rel;
      } catch (const json::exception&) {
      }
    }
  }
  return "/base" + e;
}

PlanResult load_sweep(const json& doc, const SweepLimits& limits) {
  SpecParse sp = parse_sweep_spec(doc, limits);
  if (!sp.ok()) {
    PlanResult r;
    r.errors = std::move(sp.errors);
    return r;
  }
  return SweepPlan::make(std::move(*sp.spec), limits);
}

PlanResult load_sweep_text(std::string_view text, const SweepLimits& limits) {
  json doc;
  if (auto err = config::parse_json_text(text, 64, doc)) {
    PlanResult r;
    r.errors.push_back(*err);
    return r;
  }
  return load_sweep(doc, limits);
}

}  // namespace octosim::sweep
