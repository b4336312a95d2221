// GET /api/runs/{id}/telemetry?format=csv|json|mcap&from=&to=&every=&compression=: a run's
// recorded rows, streamed (chunked transfer coding); CSV and JSON gzip when the client accepts it,
// MCAP (application/vnd.mcap) with zstd or uncompressed chunks.
#include <memory>

#include "http/api.hpp"
#include "http/api_support.hpp"
#include "http/gzip.hpp"
#include "http/problem.hpp"
#include "http/telemetry_body.hpp"
#include "http/text_util.hpp"
#include "store/run_id.hpp"

namespace octosim::http {

void add_telemetry_routes(Router& router, ApiContext& ctx) {
  router.add("GET", "/api/runs/{id}/telemetry", [&ctx](const Request& req, const RouteParams& p, Done done) {
    const std::string& id = p["id"];
    if (!store::is_valid_run_id(id)) return done(problem(404, "no run with this id", "run-not-found"));
    auto q = parse_query(req.query);
    if (!q) return done(query_escape_problem(req.query));
    TelemetryFormat format = TelemetryFormat::json;
    bool mcap = false;
    if (auto f = query_value(*q, "format")) {
      if (*f == "csv")
        format = TelemetryFormat::csv;
      else if (*f == "mcap")
        mcap = true;
      else if (*f != "json")
        return done(query_problem("format", "must be csv, json or mcap, got " + quote_input(*f)));
    }
    export_::McapCompression compression = export_::default_compression();
    if (auto c = query_value(*q, "compression")) {
      if (!mcap) return done(query_problem("compression", "only with format=mcap"));
      if (*c == "none")
        compression = export_::McapCompression::none;
      else if (*c == "zstd" && export_::zstd_available())
        compression = export_::McapCompression::zstd;
      else
        return done(query_problem(
            "compression", (export_::zstd_available() ? "must be zstd or none, got "
                                                      : "must be none (this build has no zstd), got ") +
                               quote_input(*c)));
    }
    export_::McapExportOptions mcap_options;
    mcap_options.compression = compression;
    if (auto p = query_value(*q, "profile")) {
      if (!mcap) return done(query_problem("profile", "only with format=mcap"));
      if (!export_::mcap_profile_valid(*p))
        return done(query_problem("profile", "must be foxglove or empty, got " + quote_input(*p)));
      mcap_options.profile = std::string(*p);
    }
    store::TelemetryQuery tq;
    if (auto f = query_value(*q, "from")) {
      auto v = parse_double(*f);
      if (!v)
        return done(query_problem("from", "must be a number of simulated seconds, got " + quote_input(*f)));
      tq.t_from = *v;
    }
    if (auto t = query_value(*q, "to")) {
      auto v = parse_double(*t);
      if (!v)
        return done(query_problem("to", "must be a number of simulated seconds, got " + quote_input(*t)));
      tq.t_to = *v;
    }
    if (tq.t_from > tq.t_to)
      return done(query_problem("to", "must be >= from (" + config::shortest(tq.t_from) + " s), got " +
                                          config::shortest(tq.t_to) + " s"));
    if (auto e = query_value(*q, "every")) {
      auto v = parse_int(*e);
      if (!v || *v < 1 || *v > 1000000)
        return done(query_problem("every", "must be an integer in [1, 1000000], got " + quote_input(*e)));
      tq.every = static_cast<std::size_t>(*v);
    }
    if (mcap) {
      // The slice's events only (export/mcap_export.hpp: /metrics at the end of the slice).
      mcap_options.t_from = tq.t_from;
      mcap_options.t_to = tq.t_to;
      // The record and events first (start time, plant, status, metrics), then the rows.
      return ctx.service.get(id, [&service = ctx.service, id, tq, mcap_options,
                                  done](service::Outcome<service::RunDetail> run) {
        if (!run.ok()) return done(problem_response(run.problem()));
        service.open_telemetry(
            id, tq,
            [&service, id, mcap_options, run = std::make_shared<service::RunDetail>(std::move(run.value())),
             done](service::Outcome<std::shared_ptr<service::TelemetryPull>> o) {
              if (!o.ok()) return done(problem_response(o.problem()));
              Response r;
              r.content_type = "application/vnd.mcap";
              r.set_header("Content-Disposition", "attachment; filename=\"" + id + ".mcap\"");
              try {
                r.stream =
                    std::make_shared<McapTelemetryBody>(service, std::move(o.value()), *run, mcap_options);
              } catch (const std::exception& e) {
                return done(problem(500, std::string("cannot export the run: ") + e.what(), "export-failed"));
              }
              done(std::move(r));
            });
      });
    }
    const bool gzip = accepts_gzip(req.header("accept-encoding"));
    ctx.service.open_telemetry(
        id, tq,
        [&service = ctx.service, id, format, gzip,
         done](service::Outcome<std::shared_ptr<service::TelemetryPull>> o) {
          if (!o.ok()) return done(problem_response(o.problem()));
          Response r;
          if (format == TelemetryFormat::csv) {
            r.content_type = "text/csv; charset=utf-8";
            r.set_header("Content-Disposition", "attachment; filename=\"" + id + ".csv\"");
          }
          if (gzip) r.set_header("Content-Encoding", "gzip");
          r.set_header("Vary", "Accept-Encoding");
          r.stream = std::make_shared<TelemetryBody>(service, std::move(o.value()), format, gzip);
          done(std::move(r));
        });
  });
}

}  // namespace octosim::http
