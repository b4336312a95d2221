#include "sweep/sweep_flight.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "config/run_config_json.hpp"
#include "engine/run_report.hpp"
#include "engine/simulation.hpp"
#include "engine/telemetry.hpp"
#include "store/run_id.hpp"

namespace octosim::sweep {

using nlohmann::json;

namespace {

/// Keeps every recorded row of one flight.
class RowBuffer final : public engine::TelemetrySink {
 public:
  void row(const engine::TelemetryRow& r) override {
    chunk.n_cols = r.size;
    chunk.data.insert(chunk.data.end(), r.v.begin(), r.v.begin() + r.size);
  }
  store::TelemetryChunk chunk;
};

bool success_of(const SuccessRule& rule, const sim::Metrics& m) {
  for (int i = 0; i < sim::kMetricAxes; ++i)
    if (const auto& t = rule.max_abs_error[static_cast<std::size_t>(i)])
      if (const double e = m.max_abs_error[static_cast<std::size_t>(i)]; !std::isnan(e) && !(e <= *t))
        return false;  // NaN: a flight shorter than the window, judged on completion
  return true;
}

using Clock = std::chrono::steady_clock;

}  // namespace

struct FlightInFlight::State {
  const SweepPlan& plan;
  FlyOptions options;
  FlownFlight out;
  config::RunConfig cfg;
  std::unique_ptr<engine::Simulation> sim;
  RowBuffer rows;
  bool keep_rows = false;
  bool over = false;  // flown, or crashed
  Clock::time_point start = Clock::now();
  double compute_s = 0.0, cpu_s = 0.0;

  State(const SweepPlan& p, const FlyOptions& o) : plan(p), options(o) {}

  void crash(const std::string& why) {
    FlightRecord& f = out.record;
    f.status = FlightStatus::crashed;
    f.success = false;
    f.error = why;
    f.metrics.assign(plan.spec().metrics.size(), std::nullopt);
    out.kept.reset();
    sim.reset();
    over = true;
  }
};

FlightInFlight::FlightInFlight(const SweepPlan& plan, std::int64_t k, int c, const FlyOptions& options)
    : s_(std::make_unique<State>(plan, options)) {
  FlightRecord& f = s_->out.record;
  f.case_index = k;
  f.controller_index = c;
  f.metrics.assign(plan.spec().metrics.size(), std::nullopt);
  try {
    f.params = plan.params(k);
    if (auto e = plan.flight_document(k, c, f.config)) throw std::invalid_argument(e->message());
    config::ParseResult pr = config::parse_run_config(f.config);
    if (!pr.ok()) throw std::invalid_argument("bad config: " + pr.errors.front().message());
    s_->cfg = *pr.config;
    s_->keep_rows = plan.spec().telemetry.keep != TelemetryKeep::none;
    s_->sim = std::make_unique<engine::Simulation>(s_->cfg);
    s_->over = s_->sim->finished();
  } catch (const std::exception& e) {
    s_->crash(e.what());
  } catch (...) {
    s_->crash("unknown exception");
  }
}

FlightInFlight::~FlightInFlight() = default;

bool FlightInFlight::over() const {
  return s_->over;
}

bool FlightInFlight::advance(long long steps) {
  if (s_->over) return true;
  const auto t0 = Clock::now();
  const double cpu0 = engine::thread_cpu_seconds();
  try {
    steps = std::min(steps, s_->sim->total_steps() - s_->sim->step_index());
    s_->sim->advance(steps, s_->keep_rows ? &s_->rows : nullptr);
    s_->over = s_->sim->finished();
  } catch (const std::exception& e) {
    s_->crash(e.what());
  } catch (...) {
    s_->crash("unknown exception");
  }
  s_->compute_s += std::chrono::duration<double>(Clock::now() - t0).count();
  s_->cpu_s += engine::thread_cpu_seconds() - cpu0;
  return s_->over;
}

FlownFlight FlightInFlight::land() {
  State& s = *s_;
  if (!s.sim) return std::move(s.out);  // crashed
  FlightRecord& f = s.out.record;
  try {
    const engine::Simulation& sim = *s.sim;
    const engine::RunOutcome& outcome = sim.outcome();
    sim::Metrics m = sim.metrics();
    engine::set_timings(m, sim.end_time(), std::chrono::duration<double>(Clock::now() - s.start).count(),
                        s.compute_s, s.cpu_s);
    f.status = outcome.status == RunStatus::completed  ? FlightStatus::completed
               : outcome.status == RunStatus::grounded ? FlightStatus::grounded
                                                       : FlightStatus::diverged;
    f.sim_time = outcome.t;
    f.error = engine::run_error(outcome.reason);
    const json metrics = engine::metrics_to_json(m);
    for (std::size_t i = 0; i < s.plan.spec().metrics.size(); ++i)
      f.metrics[i] = metric_value(metrics, s.plan.spec().metrics[i]);
    f.success = f.status == FlightStatus::completed && success_of(s.plan.spec().success, m);
    const TelemetryKeep keep = s.plan.spec().telemetry.keep;
    if (keep == TelemetryKeep::every || (keep == TelemetryKeep::failures && !f.success)) {
      const std::int64_t k = f.case_index;
      KeptRun kept;
      kept.run.id = store::new_run_id();
      kept.run.name = (s.plan.spec().name.empty() ? "sweep " + s.plan.hash() : s.plan.spec().name) +
                      ", case " + std::to_string(k) + ", " + s.plan.controller_label(f.controller_index);
      kept.run.scenario = s.cfg.scenario;
      kept.run.config = config::to_json(s.cfg);
      kept.run.controller = kept.run.config["controller"]["type"].get<std::string>();
      kept.run.version = s.options.version;
      kept.run.git_commit = s.options.git_commit;
      kept.run.columns = engine::run_telemetry_columns(s.cfg);
      kept.rows = std::move(s.rows.chunk);
      for (const auto& e : sim.events())
        kept.events.push_back({e.t, e.kind, json::object({{"detail", e.detail}})});
      kept.finish.status = outcome.status;
      kept.finish.reason = f.error;
      kept.finish.metrics = metrics;
      kept.finish.sim_time = outcome.t;
      s.out.kept = std::move(kept);
    }
  } catch (const std::exception& e) {
    s.crash(e.what());
  } catch (...) {
    s.crash("unknown exception");
  }
  s.sim.reset();
  return std::move(s.out);
}

std::optional<FlownFlight> fly_flight(const SweepPlan& plan, std::int64_t k, int c, const FlyOptions& o) {
  FlightInFlight flight(plan, k, c, o);
  if (!o.cancel) {
    flight.advance(std::numeric_limits<long long>::max());
  } else {
    while (!flight.advance(engine::kCancelCheckSteps))
      if (o.cancel->load(std::memory_order_relaxed)) return std::nullopt;
  }
  return flight.land();
}

}  // namespace octosim::sweep
