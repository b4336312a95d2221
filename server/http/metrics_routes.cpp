// GET /metrics: Prometheus text of the runs by status, the engine, the store writer and the
// HTTP layer.
#include <string>

#include "http/api.hpp"
#include "http/api_support.hpp"
#include "http/problem.hpp"
#include "http/text_util.hpp"

namespace octosim::http {

namespace {

void gauge(std::string& out, const char* name, const char* help, const std::string& value) {
  out += std::string("# HELP ") + name + " " + help + "\n# TYPE " + name + " gauge\n" + name + " " + value +
         "\n";
}

void counter(std::string& out, const char* name, const char* help, const std::string& value) {
  out += std::string("# HELP ") + name + " " + help + "\n# TYPE " + name + " counter\n" + name + " " + value +
         "\n";
}

}  // namespace

void add_metrics_routes(Router& router, ApiContext& ctx) {
  router.add("GET", "/metrics", [&ctx](const Request&, const RouteParams&, Done done) {
    ctx.service.status_counts([&ctx, done](service::Outcome<service::StatusCounts> c) {
      if (!c.ok()) return done(problem_response(c.problem()));
      const engine::EngineStats s = ctx.service.engine_stats();
      std::string out = "# HELP octosim_runs Runs in the database, by status.\n# TYPE octosim_runs gauge\n";
      for (const auto& [status, n] : c.value().runs)
        out += std::string("octosim_runs{status=\"") + to_string(status) + "\"} " + std::to_string(n) + "\n";
      gauge(out, "octosim_queue_depth", "Runs waiting for a worker.", std::to_string(s.queued));
      gauge(out, "octosim_active_runs", "Runs being advanced.", std::to_string(s.active));
      gauge(out, "octosim_workers", "Worker threads.", std::to_string(s.workers));
      auto number = [](double x) {
        std::string t;
        append_number(t, x, "0");
        return t;
      };
      gauge(out, "octosim_cpu_budget_cores", "CPU the paced runs may claim [cores].", number(s.cpu_budget));
      gauge(out, "octosim_paced_cores_in_use", "CPU claimed by the running paced runs [cores].",
            number(s.paced_in_use));
      gauge(out, "octosim_batch_running", "Batch slots held: pace-0 runs and sweep chains.",
            std::to_string(s.batch_running));
      gauge(out, "octosim_batch_allowed", "Batch slots (the workers).", std::to_string(s.batch_allowed));
      out +=
          "# HELP octosim_queued_runs Runs waiting to start, by class.\n# TYPE octosim_queued_runs gauge\n";
      out += "octosim_queued_runs{class=\"paced\"} " + std::to_string(s.queued_paced) + "\n";
      out += "octosim_queued_runs{class=\"batch\"} " + std::to_string(s.queued_batch) + "\n";
      out +=
          "# HELP octosim_run_cost Learned CPU-seconds per simulated second, by kind of run.\n"
          "# TYPE octosim_run_cost gauge\n";
      for (const auto& l : s.learned)
        out += "octosim_run_cost{kind=\"" + l.kind + "\"} " + number(l.cpu_per_sim_second) + "\n";
      gauge(out, "octosim_busy_workers", "Worker threads busy now.", std::to_string(s.busy_workers));
      std::string sps;
      append_number(sps, s.steps_per_second, "0");
      gauge(out, "octosim_steps_per_second", "Control steps per second, recent average over all runs.", sps);
      gauge(out, "octosim_viewers", "Viewers subscribed to live runs.", std::to_string(s.viewers));
      counter(out, "octosim_steps_total", "Control steps simulated since start.",
              std::to_string(s.total_steps));
      const store::WriterStats& ws = c.value().writer;
      gauge(out, "octosim_store_queue", "Jobs waiting for the store writer.", std::to_string(ws.queued));
      counter(out, "octosim_store_jobs_failed_total", "Store writes that failed.",
              std::to_string(ws.jobs_failed));
      gauge(out, "octosim_finished_cache_bytes",
            "Bytes of finished runs' bodies kept for GET /api/runs/{id}.",
            std::to_string(ctx.finished.bytes()));
      ctx.metrics.append_prometheus(out);
      Response r;
      r.content_type = "text/plain; version=0.0.4; charset=utf-8";
      r.body = std::move(out);
      done(std::move(r));
    });
  });
}

}  // namespace octosim::http
