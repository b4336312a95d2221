#include "sweep/sweep_spec.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

#include "engine/run_report.hpp"
#include "store/run_repository.hpp"

namespace octosim::sweep {

using nlohmann::json;

namespace {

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
  return engine::metric_paths();
}

std::optional<double> metric_value(const json& metrics, std::string_view path) {
  const json* node = &metrics;
  std::size_t start = 0;
  while (true) {
    const std::size_t slash = path.find('/', start);
    const std::string key(
        path.substr(start, slash == std::string_view::npos ? std::string_view::npos : slash - start));
    if (node->is_array()) {  // an element of a fixed-size figure, by its index
      std::size_t i = 0;
      const auto [end, ec] = std::from_chars(key.data(), key.data() + key.size(), i);
      if (ec != std::errc{} || end != key.data() + key.size() || i >= node->size()) return std::nullopt;
      node = &(*node)[i];
    } else {
      if (!node->is_object()) return std::nullopt;
      auto it = node->find(key);
      if (it == node->end()) return std::nullopt;
      node = &*it;
    }
    if (slash == std::string_view::npos) break;
    start = slash + 1;
  }
  // A figure not measured is null in JSON text, but NaN in a document not yet written out.
  if (!node->is_number() || !std::isfinite(node->get<double>())) return std::nullopt;
  return node->get<double>();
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

}  // namespace octosim::sweep
