#include "sweep/sweep_plan.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "sweep/counter_rng.hpp"
#include "sweep/sweep_pointer.hpp"

namespace octosim::sweep {

using nlohmann::json;

namespace {
constexpr std::uint64_t kFlightSeedStream = stream_of("flight seed");
}  // namespace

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

std::optional<int> SweepPlan::controller_index(std::string_view text) const {
  for (int c = 0; c < n_controllers(); ++c)
    if (controller_label(c) == text) return c;
  if (text.empty() || text.size() > 3 || (text.size() > 1 && text[0] == '0')) return std::nullopt;
  int c = 0;
  for (char ch : text) {
    if (ch < '0' || ch > '9') return std::nullopt;
    c = c * 10 + (ch - '0');
  }
  if (c >= n_controllers()) return std::nullopt;
  return c;
}

std::string SweepPlan::controller_list() const {
  std::string out;
  for (int c = 0; c < n_controllers(); ++c)
    out += (c ? ", " : "") + controller_label(c) + " (" + std::to_string(c) + ")";
  return out;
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
