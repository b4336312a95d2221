// The sweeps resource: POST/GET /api/sweeps, POST /api/sweeps/import, GET/DELETE
// /api/sweeps/{id}, POST .../cancel, GET .../cases, .../cases/{case}/{controller},
// .../results.csv, .../progress (server-sent events).
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>

#include "http/api.hpp"
#include "http/api_support.hpp"
#include "http/problem.hpp"
#include "http/run_views.hpp"
#include "http/sweep_bodies.hpp"
#include "http/sweep_views.hpp"
#include "http/text_util.hpp"
#include "store/run_id.hpp"

namespace octosim::http {

using nlohmann::json;

namespace {

constexpr auto kProgressInterval = std::chrono::milliseconds(250);

Response no_such_sweep() {
  return problem(404, "no sweep with this id", "sweep-not-found");
}

/// The service's refusal as HTTP. A query parameter it refuses (a metric or a controller the
/// sweep does not have) is answered as the routes' own parameter errors are.
Response sweep_problem(const service::Problem& p) {
  if (p.code == "invalid-parameter" && !p.fields.empty())
    return bad_param(p.fields.front().pointer, p.fields.front().detail);
  return problem_response(p);
}

/// Calls `then` when the caller may `action` the sweep (its owner or the teacher in a lab
/// class; anyone in open mode; the teacher with a token), else answers 401, 403 or 404.
void when_may_change(ApiContext& ctx, service::SweepService& sweeps, const Request& req,
                     const std::string& id, const char* action, Done done, std::function<void(Done)> then) {
  const Caller caller = ctx.access.caller(req);
  if (!ctx.access.needs_owner(caller)) {
    if (auto refused = ctx.access.may_change(caller, nullptr, "sweep", action))
      return done(to_problem(*refused));
    return then(std::move(done));
  }
  sweeps.owner(id, [&ctx, caller, action, done = std::move(done),
                    then = std::move(then)](service::Outcome<service::Owner> o) mutable {
    if (!o.ok()) return done(sweep_problem(o.problem()));
    if (auto refused = ctx.access.may_change(caller, &o.value(), "sweep", action))
      return done(to_problem(*refused));
    then(std::move(done));
  });
}

void create_sweep(ApiContext& ctx, service::SweepService& sweeps, const Request& req, Done done) {
  json doc;
  if (auto err = parse_body(req, doc)) return done(std::move(*err));
  sweeps.create(std::move(doc), ctx.access.caller(req).as_owner(),
                [done](service::Outcome<service::CreatedSweep> c) {
                  if (!c.ok()) return done(sweep_problem(c.problem()));
                  const std::string& id = c.value().sweep.record.id;
                  json body = sweep_summary_json(c.value().sweep);
                  body["spec"] = c.value().sweep.record.spec;
                  Response r = json_response(202, body);
                  r.set_header("Location", "/api/sweeps/" + id);
                  done(std::move(r));
                });
}

void import_sweep(service::SweepService& sweeps, const Request& req, Done done) {
  const std::string_view type = req.header("content-type");
  if (!type.empty() && !type.starts_with("application/vnd.sqlite3") &&
      !type.starts_with("application/octet-stream"))
    return done(problem(415, "send the sweep file as application/vnd.sqlite3 (or application/octet-stream)",
                        "unsupported-media-type"));
  sweeps.import(req.body, [done](service::Outcome<service::ImportedSweep> r) {
    if (!r.ok()) return done(sweep_problem(r.problem()));
    json links = json::array();
    for (const auto& id : r.value().ids) links.push_back(sweep_links(id));
    Response res = json_response(
        201,
        {{"ids", r.value().ids}, {"flights_added", r.value().flights_added}, {"links", std::move(links)}});
    if (!r.value().ids.empty()) res.set_header("Location", "/api/sweeps/" + r.value().ids.front());
    done(std::move(res));
  });
}

void get_sweep(service::SweepService& sweeps, const std::string& id, const Request& req, Done done) {
  auto q = parse_query(req.query);
  if (!q) return done(bad_param("query", "malformed percent-escape"));
  bool with_aggregates = true;
  if (auto a = query_value(*q, "aggregates")) {
    if (*a == "0" || *a == "false")
      with_aggregates = false;
    else if (*a != "1" && *a != "true")
      return done(bad_param("aggregates", "must be true or false"));
  }
  std::string worst_by;
  if (auto w = query_value(*q, "worst_by")) worst_by = *w;
  std::size_t worst_n = sweep::AggregateOptions{}.worst_n;
  if (auto n = query_value(*q, "worst_n")) {
    auto v = parse_int(*n);
    if (!v || *v < 0 || *v > 1000) return done(bad_param("worst_n", "must be an integer in [0, 1000]"));
    worst_n = static_cast<std::size_t>(*v);
  }
  sweeps.get(id, with_aggregates, std::move(worst_by), worst_n,
             [done](service::Outcome<service::SweepDetail> d) {
               if (!d.ok()) return done(sweep_problem(d.problem()));
               done(json_response(200, sweep_detail_json(d.value())));
             });
}

void list_cases(service::SweepService& sweeps, const std::string& id, const Request& req, Done done) {
  auto q = parse_query(req.query);
  if (!q) return done(bad_param("query", "malformed percent-escape"));
  sweep::FlightQuery fq;
  std::string sort;
  if (auto s = query_value(*q, "sort"); s && *s != "case") sort = *s;
  if (auto o = query_value(*q, "order")) {
    if (*o == "desc")
      fq.descending = true;
    else if (*o != "asc")
      return done(bad_param("order", "must be asc or desc"));
  }
  std::string controller;  // a label or an index, resolved against the sweep's controllers
  if (auto c = query_value(*q, "controller")) controller = *c;
  if (auto s = query_value(*q, "status"); s && !s->empty()) {
    fq.status = sweep::parse_flight_status(*s);
    if (!fq.status) return done(bad_param("status", "must be completed, diverged, grounded or crashed"));
  }
  if (auto l = query_value(*q, "limit")) {
    auto v = parse_int(*l);
    if (!v || *v < 1 || *v > 1000) return done(bad_param("limit", "must be an integer in [1, 1000]"));
    fq.limit = static_cast<int>(*v);
  }
  if (auto o = query_value(*q, "offset")) {
    auto v = parse_int(*o);
    if (!v || *v < 0) return done(bad_param("offset", "must be an integer >= 0"));
    fq.offset = *v;
  }
  const std::int64_t offset = fq.offset;
  sweeps.flights(id, fq, std::move(sort), std::move(controller),
                 [offset, done](service::Outcome<service::FlightPageView> page) {
                   if (!page.ok()) return done(sweep_problem(page.problem()));
                   done(json_response(200, flight_page_json(page.value(), offset)));
                 });
}

void get_case(service::SweepService& sweeps, const std::string& id, const RouteParams& p, Done done) {
  auto k = parse_int(p["case"]);
  if (!k || *k < 0) return done(problem(404, "a case is a number >= 0", "flight-not-found"));
  auto controller = percent_decode(p["controller"], false);  // a label may hold "#": "pid%231"
  if (!controller)
    return done(problem(404, "malformed percent-escape in the controller", "flight-not-found"));
  sweeps.flight(id, *k, std::move(*controller), [done](service::Outcome<service::FlightView> f) {
    if (!f.ok()) return done(sweep_problem(f.problem()));
    done(json_response(200, flight_json(f.value())));
  });
}

void results_csv(service::SweepService& sweeps, const std::string& id, Done done) {
  sweeps.open_csv(id, [&sweeps, id, done](service::Outcome<std::shared_ptr<service::SweepCsvPull>> o) {
    if (!o.ok()) return done(sweep_problem(o.problem()));
    Response r;
    r.content_type = "text/csv; charset=utf-8";
    r.set_header("Content-Disposition", "attachment; filename=\"sweep-" + id + ".csv\"");
    r.stream = std::make_shared<SweepCsvBody>(sweeps, std::move(o.value()));
    done(std::move(r));
  });
}

void progress_stream(service::SweepService& sweeps, const std::string& id, Done done) {
  // Looked up first, so an unknown id is a plain 404 rather than an empty stream.
  sweeps.progress(id, [&sweeps, id, done](service::Outcome<service::SweepProgressView> p) {
    if (!p.ok()) return done(sweep_problem(p.problem()));
    Response r;
    r.content_type = "text/event-stream";
    r.set_header("Cache-Control", "no-store");
    r.stream = std::make_shared<SweepProgressBody>(sweeps, id, kProgressInterval);
    done(std::move(r));
  });
}

void cancel_sweep(service::SweepService& sweeps, const std::string& id, Done done) {
  sweeps.cancel(id, [id, done](service::Outcome<RunStatus> was) {
    if (!was.ok()) return done(sweep_problem(was.problem()));
    done(json_response(202, {{"id", id}, {"was", octosim::to_string(was.value())}, {"status", "cancelled"}}));
  });
}

void delete_sweep(service::SweepService& sweeps, const std::string& id, Done done) {
  sweeps.remove(id, [done](service::Outcome<bool> r) {
    if (!r.ok()) return done(sweep_problem(r.problem()));
    Response res;
    res.status = 204;
    res.content_type.clear();
    done(std::move(res));
  });
}

/// A handler for /api/sweeps/{id}...: junk ids are a 404 at once.
template <class F>
Handler for_sweep(F f) {
  return [f = std::move(f)](const Request& req, const RouteParams& p, Done done) {
    const std::string& id = p["id"];
    if (!store::is_valid_run_id(id)) return done(no_such_sweep());
    f(id, req, p, std::move(done));
  };
}

}  // namespace

void add_sweep_routes(Router& router, ApiContext& ctx, service::SweepService& sweeps) {
  router.add("POST", "/api/sweeps", [&ctx, &sweeps](const Request& req, const RouteParams&, Done done) {
    create_sweep(ctx, sweeps, req, std::move(done));
  });
  router.add("GET", "/api/sweeps", [&sweeps](const Request&, const RouteParams&, Done done) {
    sweeps.list([done](service::Outcome<std::vector<service::SweepView>> l) {
      if (!l.ok()) return done(sweep_problem(l.problem()));
      json out = json::array();
      for (const auto& v : l.value()) out.push_back(sweep_summary_json(v));
      done(json_response(200, {{"sweeps", std::move(out)}}));
    });
  });
  router.add(
      "POST", "/api/sweeps/import", [&ctx, &sweeps](const Request& req, const RouteParams&, Done done) {
        // An imported sweep has no owner: in a lab class it is the teacher's to bring in.
        if (ctx.access.students() && !ctx.access.caller(req).teacher())
          return done(problem(403, "in a lab class only the teacher may import a sweep file", "not-owner"));
        import_sweep(sweeps, req, std::move(done));
      });
  router.add("GET", "/api/sweeps/{id}",
             for_sweep([&sweeps](const std::string& id, const Request& req, const RouteParams&, Done done) {
               get_sweep(sweeps, id, req, std::move(done));
             }));
  router.add(
      "DELETE", "/api/sweeps/{id}",
      for_sweep([&ctx, &sweeps](const std::string& id, const Request& req, const RouteParams&, Done done) {
        when_may_change(ctx, sweeps, req, id, "delete", std::move(done),
                        [&sweeps, id](Done d) { delete_sweep(sweeps, id, std::move(d)); });
      }));
  router.add(
      "POST", "/api/sweeps/{id}/cancel",
      for_sweep([&ctx, &sweeps](const std::string& id, const Request& req, const RouteParams&, Done done) {
        when_may_change(ctx, sweeps, req, id, "cancel", std::move(done),
                        [&sweeps, id](Done d) { cancel_sweep(sweeps, id, std::move(d)); });
      }));
  router.add("GET", "/api/sweeps/{id}/cases",
             for_sweep([&sweeps](const std::string& id, const Request& req, const RouteParams&, Done done) {
               list_cases(sweeps, id, req, std::move(done));
             }));
  router.add("GET", "/api/sweeps/{id}/cases/{case}/{controller}",
             for_sweep([&sweeps](const std::string& id, const Request&, const RouteParams& p, Done done) {
               get_case(sweeps, id, p, std::move(done));
             }));
  router.add("GET", "/api/sweeps/{id}/results.csv",
             for_sweep([&sweeps](const std::string& id, const Request&, const RouteParams&, Done done) {
               results_csv(sweeps, id, std::move(done));
             }));
  router.add("GET", "/api/sweeps/{id}/progress",
             for_sweep([&sweeps](const std::string& id, const Request&, const RouteParams&, Done done) {
               progress_stream(sweeps, id, std::move(done));
             }));
}

}  // namespace octosim::http
