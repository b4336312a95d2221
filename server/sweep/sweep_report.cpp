#include "sweep/sweep_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "config/run_config_json.hpp"
#include "sim/flight_verdict.hpp"
#include "sim/metrics.hpp"

namespace octosim::sweep {

using nlohmann::json;

namespace {

int rank_class(FlightStatus s) {
  return s == FlightStatus::crashed    ? 0
         : s == FlightStatus::diverged ? 1
         : s == FlightStatus::grounded ? 2
                                       : 3;
}

void count_cause(CauseCounts& c, const std::optional<std::string>& error) {
  switch (sim::cause_in_reason(error ? std::string_view(*error) : std::string_view())) {
    case sim::VerdictCause::infeasible:
      ++c.infeasible;
      break;
    case sim::VerdictCause::saturated:
      ++c.saturated;
      break;
    case sim::VerdictCause::grounded:
      ++c.grounded;
      break;
    case sim::VerdictCause::unstable:
      ++c.unstable;
      break;
    case sim::VerdictCause::none:  // flown by a build without the judge
      ++c.unknown;
      break;
  }
}

json causes_json(const CauseCounts& c) {
  json out = {{"infeasible", c.infeasible},
              {"saturated", c.saturated},
              {"grounded", c.grounded},
              {"unstable", c.unstable}};
  if (c.unknown > 0) out["unknown"] = c.unknown;
  return out;
}

/// True when a is a worse flight than b.
bool worse(const WorstFlight& a, const WorstFlight& b) {
  if (rank_class(a.status) != rank_class(b.status)) return rank_class(a.status) < rank_class(b.status);
  if (a.status == FlightStatus::diverged && a.sim_time != b.sim_time) return a.sim_time < b.sim_time;
  if (a.status == FlightStatus::completed && a.value.has_value() != b.value.has_value())
    return a.value.has_value();
  if (a.status == FlightStatus::completed && a.value && *a.value != *b.value) return *a.value > *b.value;
  if (a.case_index != b.case_index) return a.case_index < b.case_index;
  return a.controller_index < b.controller_index;
}

json number_or_null(double x) {
  return std::isfinite(x) ? json(x) : json(nullptr);
}

json interval_json(const Interval& i) {
  return json::array({number_or_null(i.lo), number_or_null(i.hi)});
}

json summary_json(const Summary& s) {
  return {{"n", s.n},
          {"mean", number_or_null(s.mean)},
          {"sd", number_or_null(s.sd)},
          {"min", number_or_null(s.min)},
          {"p5", number_or_null(s.p5)},
          {"p25", number_or_null(s.p25)},
          {"p50", number_or_null(s.p50)},
          {"p75", number_or_null(s.p75)},
          {"p95", number_or_null(s.p95)},
          {"max", number_or_null(s.max)}};
}

void csv_field(std::string& out, std::string_view v) {
  if (v.find_first_of(",\"\r\n") == std::string_view::npos) {
    out += v;
    return;
  }
  out += '"';
  for (char ch : v) {
    if (ch == '"') out += '"';
    out += ch;
  }
  out += '"';
}

std::string percent(double x) {
  if (std::isnan(x)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", 100.0 * x);
  return buf;
}

std::string pad(std::string s, std::size_t w, bool left = false) {
  if (s.size() >= w) return s;
  return left ? s + std::string(w - s.size(), ' ') : std::string(w - s.size(), ' ') + s;
}

}  // namespace

std::string table_number(double x) {
  if (std::isnan(x)) return "-";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  if (x == 0) return "0";
  char buf[64];
  const double mag = std::fabs(x);
  if (mag < 1e-4 || mag >= 1e9) {  // beyond a table's ordinary magnitudes only
    std::snprintf(buf, sizeof buf, "%.3e", x);
    return buf;
  }
  // 4 significant digits: as many decimals as the magnitude leaves (none from 1000 up, so
  // 123456 reads 123456), with the trailing zeros of the decimals dropped.
  const int exponent = static_cast<int>(std::floor(std::log10(mag)));
  const int decimals = std::max(0, kTableDigits - 1 - exponent);
  std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
  std::string out = buf;
  if (out.find('.') != std::string::npos) {
    out.erase(out.find_last_not_of('0') + 1);
    if (out.back() == '.') out.pop_back();
  }
  if (out == "-0") out = "0";
  return out;
}

SweepPlan stored_plan(const SweepRecord& sweep) {
  SweepLimits limits;
  limits.hard_max_cases = std::numeric_limits<std::int64_t>::max() / 2;
  limits.validate_cases = false;
  SpecParse sp = parse_sweep_spec(sweep.spec, limits);
  if (!sp.ok())
    throw std::invalid_argument("sweep " + sweep.id +
                                ": the stored spec does not read back: " + sp.errors.front().message());
  PlanResult pr = SweepPlan::make(std::move(*sp.spec), limits);
  if (!pr.ok())
    throw std::invalid_argument("sweep " + sweep.id +
                                ": the stored spec does not read back: " + pr.errors.front().message());
  return std::move(*pr.plan);
}

SweepAggregates aggregate_sweep(SweepRepository& repo, const SweepRecord& sweep, const SweepPlan& plan,
                                const AggregateOptions& options) {
  const std::vector<std::string>& names = plan.spec().metrics;
  const std::size_t n_metrics = names.size();
  const auto n_ctrl = static_cast<std::size_t>(plan.n_controllers());
  SweepAggregates out;
  out.metrics = names;
  out.worst_metric = std::clamp(options.worst_metric, 0, static_cast<int>(n_metrics) - 1);
  out.controllers.resize(n_ctrl);
  for (std::size_t c = 0; c < n_ctrl; ++c) {
    out.controllers[c].label = plan.controller_label(static_cast<int>(c));
    out.controllers[c].missing.assign(n_metrics, 0);
  }

  // values[c][m]: controller c's completed values of metric m; pair_values[p][m]: (a, b) lists.
  std::vector<std::vector<std::vector<double>>> values(n_ctrl, std::vector<std::vector<double>>(n_metrics));
  std::vector<std::pair<int, int>> pairs;
  for (std::size_t a = 0; a < n_ctrl; ++a)
    for (std::size_t b = a + 1; b < n_ctrl; ++b) pairs.emplace_back(static_cast<int>(a), static_cast<int>(b));
  std::vector<std::vector<std::pair<std::vector<double>, std::vector<double>>>> pair_values(
      pairs.size(), std::vector<std::pair<std::vector<double>, std::vector<double>>>(n_metrics));

  // The current case's flights, to pair them once the case is read.
  std::int64_t current = -1;
  std::vector<std::optional<std::vector<std::optional<double>>>> in_case(n_ctrl);
  auto close_case = [&] {
    for (std::size_t p = 0; p < pairs.size(); ++p) {
      const auto& a = in_case[static_cast<std::size_t>(pairs[p].first)];
      const auto& b = in_case[static_cast<std::size_t>(pairs[p].second)];
      if (!a || !b) continue;
      for (std::size_t m = 0; m < n_metrics; ++m)
        if ((*a)[m] && (*b)[m]) {
          pair_values[p][m].first.push_back(*(*a)[m]);
          pair_values[p][m].second.push_back(*(*b)[m]);
        }
    }
    for (auto& x : in_case) x.reset();
  };

  repo.for_each_flight(sweep.id, names, [&](const FlightRecord& f) {
    if (f.controller_index < 0 || static_cast<std::size_t>(f.controller_index) >= n_ctrl) return;
    if (f.case_index != current) {
      close_case();
      current = f.case_index;
    }
    ++out.flights_recorded;
    const auto c = static_cast<std::size_t>(f.controller_index);
    ControllerAggregate& agg = out.controllers[c];
    ++agg.flights;
    if (f.success) ++agg.successes;
    switch (f.status) {
      case FlightStatus::completed:
        ++agg.completed;
        for (std::size_t m = 0; m < n_metrics; ++m) {
          if (f.metrics[m])
            values[c][m].push_back(*f.metrics[m]);
          else
            ++agg.missing[m];
        }
        in_case[c] = f.metrics;
        break;
      case FlightStatus::diverged:
        ++agg.diverged;
        count_cause(agg.causes, f.error);
        break;
      case FlightStatus::grounded:
        ++agg.grounded;
        count_cause(agg.causes, f.error);
        break;
      case FlightStatus::crashed:
        ++agg.crashed;
        break;
    }
    if (options.worst_n > 0) {
      WorstFlight w{
          f.case_index, f.controller_index, f.status, f.metrics[static_cast<std::size_t>(out.worst_metric)],
          f.sim_time,   f.params,           f.error};
      if (out.worst.size() < options.worst_n || worse(w, out.worst.back())) {
        out.worst.insert(std::upper_bound(out.worst.begin(), out.worst.end(), w, worse), std::move(w));
        if (out.worst.size() > options.worst_n) out.worst.pop_back();
      }
    }
  });
  close_case();

  for (std::size_t c = 0; c < n_ctrl; ++c) {
    ControllerAggregate& agg = out.controllers[c];
    agg.success_rate = agg.flights > 0 ? static_cast<double>(agg.successes) / static_cast<double>(agg.flights)
                                       : std::numeric_limits<double>::quiet_NaN();
    agg.success_ci =
        wilson_interval(static_cast<std::size_t>(agg.successes), static_cast<std::size_t>(agg.flights));
    for (std::size_t m = 0; m < n_metrics; ++m) agg.metrics.push_back(summarize(values[c][m]));
  }
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    PairAggregate pa{pairs[p].first, pairs[p].second, {}};
    for (std::size_t m = 0; m < n_metrics; ++m)
      pa.metrics.push_back(paired_difference(pair_values[p][m].first, pair_values[p][m].second));
    out.pairs.push_back(std::move(pa));
  }
  return out;
}

json to_json(const SweepRecord& s) {
  return {{"id", s.id},
          {"name", s.name},
          {"spec_hash", s.spec_hash},
          {"status", octosim::to_string(s.status)},
          {"created_at", s.created_at},
          {"started_at", s.started_at ? json(*s.started_at) : json(nullptr)},
          {"finished_at", s.finished_at ? json(*s.finished_at) : json(nullptr)},
          {"shard_index", s.shard_index},
          {"shard_count", s.shard_count},
          {"n_cases", s.n_cases},
          {"n_flights", s.n_flights},
          {"shard_flights", s.shard_flights},
          {"flights_recorded", s.flights_recorded},
          {"error", s.error ? json(*s.error) : json(nullptr)},
          {"version", s.version},
          {"git_commit", s.git_commit},
          {"spec", s.spec}};
}

json to_json(const SweepAggregates& a, const SweepPlan& plan) {
  json controllers = json::array();
  for (const auto& c : a.controllers) {
    json metrics = json::object();
    for (std::size_t m = 0; m < a.metrics.size(); ++m) {
      json summary = summary_json(c.metrics[m]);
      summary["missing"] = m < c.missing.size() ? c.missing[m] : 0;
      metrics[a.metrics[m]] = std::move(summary);
    }
    controllers.push_back({{"label", c.label},
                           {"flights", c.flights},
                           {"completed", c.completed},
                           {"diverged", c.diverged},
                           {"grounded", c.grounded},
                           {"crashed", c.crashed},
                           {"causes", causes_json(c.causes)},
                           {"successes", c.successes},
                           {"success_rate", number_or_null(c.success_rate)},
                           {"success_ci95", interval_json(c.success_ci)},
                           {"metrics", metrics}});
  }
  json paired = json::array();
  for (const auto& p : a.pairs) {
    json metrics = json::object();
    for (std::size_t m = 0; m < a.metrics.size(); ++m) {
      const PairedDifference& d = p.metrics[m];
      metrics[a.metrics[m]] = {{"n", d.n},
                               {"mean", number_or_null(d.mean)},
                               {"sd", number_or_null(d.sd)},
                               {"ci95", interval_json(d.ci)}};
    }
    paired.push_back({{"a", plan.controller_label(p.a)},
                      {"b", plan.controller_label(p.b)},
                      {"difference", "a - b"},
                      {"metrics", metrics}});
  }
  json worst = json::array();
  for (const auto& w : a.worst)
    worst.push_back({{"case", w.case_index},
                     {"controller", plan.controller_label(w.controller_index)},
                     {"status", to_string(w.status)},
                     {"value", w.value ? json(*w.value) : json(nullptr)},
                     {"sim_time", w.sim_time},
                     {"params", w.params},
                     {"error", w.error ? json(*w.error) : json(nullptr)}});
  return {{"metrics", a.metrics},
          {"flights_recorded", a.flights_recorded},
          {"controllers", controllers},
          {"paired", paired},
          {"worst",
           {{"metric", a.metrics.empty() ? "" : a.metrics[static_cast<std::size_t>(a.worst_metric)]},
            {"flights", worst}}}};
}

json to_json(const FlightRecord& f, const SweepPlan& plan) {
  json metrics = json::object();
  for (std::size_t m = 0; m < plan.spec().metrics.size(); ++m)
    metrics[plan.spec().metrics[m]] =
        m < f.metrics.size() && f.metrics[m] ? json(*f.metrics[m]) : json(nullptr);
  json out = {{"case", f.case_index},
              {"controller", plan.controller_label(f.controller_index)},
              {"controller_index", f.controller_index},
              {"params", f.params},
              {"status", to_string(f.status)},
              {"success", f.success},
              {"sim_time", f.sim_time},
              {"metrics", metrics},
              {"error", f.error ? json(*f.error) : json(nullptr)},
              {"run_id", f.run_id ? json(*f.run_id) : json(nullptr)}};
  if (!f.config.empty()) out["config"] = f.config;
  return out;
}

std::string format_report(const SweepRecord& sweep, const SweepPlan& plan, const SweepAggregates& a) {
  std::string out;
  out += "sweep " + sweep.spec_hash + (sweep.name.empty() ? "" : " \"" + sweep.name + "\"") + ": " +
         std::to_string(plan.n_cases()) + " cases x " + std::to_string(plan.n_controllers()) +
         " controllers = " + std::to_string(plan.n_flights()) + " flights, " +
         std::to_string(a.flights_recorded) + " recorded (" + octosim::to_string(sweep.status) + ")\n";
  std::string rule;
  for (int i = 0; i < sim::kMetricAxes; ++i)
    if (const auto& t = plan.spec().success.max_abs_error[static_cast<std::size_t>(i)])
      rule +=
          std::string(rule.empty() ? "" : ", ") + sim::kMetricAxisNames[i] + " <= " + config::shortest(*t);
  out += "success: completed" +
         (rule.empty()
              ? std::string()
              : " and max |error| over t >= " + config::shortest(sim::kMaxErrorFrom) + " s: " + rule +
                    " (flights of " + config::shortest(sim::kMaxErrorFrom) + " s or less: completed alone)") +
         "\n";
  std::size_t w = 8;
  for (const auto& m : a.metrics) w = std::max(w, m.size() + 2);

  for (const auto& c : a.controllers) {
    out += "\n" + c.label + ": " + std::to_string(c.flights) + " flights, " + std::to_string(c.completed) +
           " completed, " + std::to_string(c.diverged) + " diverged, " + std::to_string(c.grounded) +
           " grounded, " + std::to_string(c.crashed) + " crashed; success " + percent(c.success_rate) +
           " % [" + percent(c.success_ci.lo) + ", " + percent(c.success_ci.hi) + "] (95 % Wilson; " +
           std::to_string(c.successes) + " of " + std::to_string(c.flights) + ")\n";
    if (c.diverged + c.grounded > 0) {
      const CauseCounts& k = c.causes;
      out += "  why the " + std::to_string(c.diverged + c.grounded) +
             " diverged or grounded were lost (judged on the true plant): " + std::to_string(k.infeasible) +
             " infeasible, " + std::to_string(k.saturated) + " saturated, " + std::to_string(k.grounded) +
             " grounded, " + std::to_string(k.unstable) + " unstable" +
             (k.unknown > 0 ? ", " + std::to_string(k.unknown) + " not judged (an older build)" : "") + "\n";
    }
    out += "  " + pad("metric", w, true) + pad("n", 7);
    for (const char* h : {"mean", "sd", "min", "p5", "p50", "p95", "max"}) out += pad(h, 12);
    out += "\n";
    for (std::size_t m = 0; m < a.metrics.size(); ++m) {
      const Summary& s = c.metrics[m];
      out += "  " + pad(a.metrics[m], w, true) + pad(std::to_string(s.n), 7);
      for (double v : {s.mean, s.sd, s.min, s.p5, s.p50, s.p95, s.max}) out += pad(table_number(v), 12);
      out += "\n";
    }
    for (std::size_t m = 0; m < a.metrics.size() && m < c.missing.size(); ++m)
      if (c.missing[m] > 0)
        out += "  " + a.metrics[m] + ": missing from " + std::to_string(c.missing[m]) + " of " +
               std::to_string(c.completed) + " completed flights (not in their run report, or null there)\n";
  }
  for (const auto& p : a.pairs) {
    out += "\npaired differences " + plan.controller_label(p.a) + " - " + plan.controller_label(p.b) +
           " (cases both completed; mean, sd and 95 % t interval):\n";
    out += "  " + pad("metric", w, true) + pad("n", 7) + pad("mean", 12) + pad("sd", 12) + "  95 % CI\n";
    for (std::size_t m = 0; m < a.metrics.size(); ++m) {
      const PairedDifference& d = p.metrics[m];
      out += "  " + pad(a.metrics[m], w, true) + pad(std::to_string(d.n), 7) + pad(table_number(d.mean), 12) +
             pad(table_number(d.sd), 12) + "  [" + table_number(d.ci.lo) + ", " + table_number(d.ci.hi) + "]";
      if (d.n >= 2 && (d.ci.lo > 0 || d.ci.hi < 0))
        out += d.mean < 0 ? "  " + plan.controller_label(p.a) + " lower"
                          : "  " + plan.controller_label(p.b) + " lower";
      out += "\n";
    }
  }
  if (!a.worst.empty()) {
    out += "\nworst flights by " + a.metrics[static_cast<std::size_t>(a.worst_metric)] + ":\n";
    for (const auto& f : a.worst) {
      out += "  case " + pad(std::to_string(f.case_index), 6) + "  " +
             pad(plan.controller_label(f.controller_index), 14, true) + pad(to_string(f.status), 10, true) +
             " " + pad(f.value ? table_number(*f.value) : "-", 10) + "  " + f.params.dump();
      if (f.error) out += "  (" + *f.error + ")";
      out += "\n";
    }
  }
  return out;
}

std::string csv_header(const SweepPlan& plan) {
  std::string buf = "case,controller";
  for (const auto& p : plan.param_pointers()) {
    buf += ',';
    csv_field(buf, p);
  }
  buf += ",status,success";
  for (const auto& m : plan.spec().metrics) buf += "," + m;
  buf += ",error\n";
  return buf;
}

void append_csv_row(std::string& buf, const SweepPlan& plan, const FlightRecord& f) {
  buf += std::to_string(f.case_index);
  buf += ',';
  csv_field(buf, plan.controller_label(f.controller_index));
  for (const auto& p : plan.param_pointers()) {
    buf += ',';
    auto it = f.params.find(p);
    if (it != f.params.end()) csv_field(buf, it->dump());
  }
  buf += ',';
  buf += to_string(f.status);
  buf += f.success ? ",1" : ",0";
  for (const auto& v : f.metrics) {
    buf += ',';
    if (v) buf += config::shortest(*v);
  }
  buf += ',';
  if (f.error) csv_field(buf, *f.error);
  buf += '\n';
}

void write_csv(SweepRepository& repo, const SweepRecord& sweep, const SweepPlan& plan, std::ostream& out) {
  std::string buf = csv_header(plan);
  repo.for_each_flight(sweep.id, plan.spec().metrics, [&](const FlightRecord& f) {
    append_csv_row(buf, plan, f);
    if (buf.size() > (1u << 16)) {
      out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
      buf.clear();
    }
  });
  out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
}

void write_json(SweepRepository& repo, const SweepRecord& sweep, const SweepPlan& plan,
                const SweepAggregates& a, std::ostream& out) {
  out << "{\"sweep\":" << to_json(sweep).dump() << ",\n\"aggregates\":" << to_json(a, plan).dump()
      << ",\n\"cases\":[";
  bool first = true;
  repo.for_each_flight(sweep.id, plan.spec().metrics, [&](const FlightRecord& f) {
    out << (first ? "\n" : ",\n") << to_json(f, plan).dump();
    first = false;
  });
  out << "\n]}\n";
}

}  // namespace octosim::sweep
