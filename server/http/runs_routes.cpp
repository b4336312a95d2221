// The runs resource: POST/GET /api/runs, GET/DELETE /api/runs/{id}, POST .../cancel,
// POST .../commands, GET /api/compare.
#include <algorithm>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <unordered_map>

#include "config/run_config_json.hpp"
#include "http/api.hpp"
#include "http/api_support.hpp"
#include "http/problem.hpp"
#include "http/run_views.hpp"
#include "http/stream_json.hpp"
#include "http/text_util.hpp"
#include "identity/student_cookie.hpp"
#include "store/run_id.hpp"

namespace octosim::http {

using nlohmann::json;

namespace {

constexpr std::size_t kMaxCompareIds = 20;

Response no_such_run() {
  return problem(404, "no run with this id", "run-not-found");
}

/// Calls `then` when the caller may `action` the run (its owner or the teacher in a lab class;
/// anyone in open mode; the teacher with a token), else answers 401, 403 or 404.
void when_may_change(ApiContext& ctx, const Request& req, const std::string& id, const char* action,
                     Done done, std::function<void(Done)> then) {
  const Caller caller = ctx.access.caller(req);
  if (!ctx.access.needs_owner(caller)) {
    if (auto refused = ctx.access.may_change(caller, nullptr, "run", action))
      return done(to_problem(*refused));
    return then(std::move(done));
  }
  ctx.service.owner(id, [&ctx, caller, action, done = std::move(done),
                         then = std::move(then)](service::Outcome<service::Owner> o) mutable {
    if (!o.ok()) return done(problem_response(o.problem()));
    if (auto refused = ctx.access.may_change(caller, &o.value(), "run", action))
      return done(to_problem(*refused));
    then(std::move(done));
  });
}

void create_run(ApiContext& ctx, const Request& req, Done done) {
  if (ctx.limiter.enabled()) {
    const auto d = ctx.limiter.take(req.client);
    if (!d.allowed) {
      Response r = problem(429, "too many runs created from this address; retry later", "rate-limited");
      r.set_header("Retry-After", std::to_string(d.retry_after_s));
      return done(std::move(r));
    }
  }
  json doc;
  if (auto err = parse_body(req, doc)) return done(std::move(*err));
  config::ParseResult parsed = config::parse_run_config(doc);
  if (!parsed.ok()) {
    std::string detail;
    for (const auto& e : parsed.errors) detail += (detail.empty() ? "" : "; ") + e.message();
    return done(problem(400, detail, "invalid-config", parsed.errors));
  }
  const Caller caller = ctx.access.caller(req);
  const bool limited = ctx.access.students() && caller.student();
  if (limited) {
    const auto live = ctx.service.live_ids();
    const auto d = ctx.student_limits.reserve(caller.id, [&](const std::string& id) {
      return std::find(live.begin(), live.end(), id) != live.end();
    });
    if (!d.allowed) {
      Response r = problem(429, d.detail, "student-limit");
      r.set_header("Retry-After", std::to_string(d.retry_after_s));
      return done(std::move(r));
    }
  }
  auto& limits = ctx.student_limits;
  ctx.service.create(std::move(*parsed.config), caller.as_owner(),
                     [&limits, limited, student = caller.id, done](service::Outcome<service::CreatedRun> c) {
                       if (limited) {
                         if (c.ok())
                           limits.created(student, c.value().id);
                         else
                           limits.not_created(student);
                       }
                       if (!c.ok()) return done(problem_response(c.problem()));
                       const std::string& id = c.value().id;
                       Response r = json_response(
                           201, {{"id", id},
                                 {"status", "queued"},
                                 {"owner", owner_json(c.value().owner.id, c.value().owner.name)},
                                 {"config", std::move(c.value().config)},
                                 {"links", run_links(id)}});
                       r.set_header("Location", "/api/runs/" + id);
                       done(std::move(r));
                     });
}

void list_runs(ApiContext& ctx, const Request& req, Done done) {
  auto q = parse_query(req.query);
  if (!q) return done(query_escape_problem(req.query));
  store::ListQuery lq;
  if (auto s = query_value(*q, "status"); s && !s->empty()) {
    lq.status = parse_run_status(*s);
    if (!lq.status)
      return done(query_problem("status",
                                "must be one of queued, running, completed, diverged, grounded, cancelled, "
                                "failed, interrupted, got " +
                                    quote_input(*s)));
  }
  if (auto l = query_value(*q, "limit")) {
    auto v = parse_int(*l);
    if (!v || *v < 1 || *v > 1000)
      return done(query_problem("limit", "must be an integer in [1, 1000], got " + quote_input(*l)));
    lq.limit = static_cast<int>(*v);
  }
  if (auto c = query_value(*q, "cursor")) {
    if (!c->empty() && !store::is_valid_run_id(*c))
      return done(query_problem("cursor", "is not a cursor of this server, got " + quote_input(*c)));
    lq.cursor = *c;
  }
  if (auto o = query_value(*q, "owner"); o && !o->empty()) {
    if (*o == "me") {
      const Caller caller = ctx.access.caller(req);
      if (!caller.student())
        return done(query_problem(
            "owner", "me needs a student's identity (POST /api/session first); this request has none"));
      lq.owner = caller.id;
    } else if (identity::is_student_id(*o)) {
      lq.owner = *o;
    } else {
      return done(
          query_problem("owner", "must be me or a student id (32 hex digits), got " + quote_input(*o)));
    }
  }
  // A finished run's entry never changes: it is written once and kept (bounded in bytes), and
  // the store reads only the id and status of those it has (the predicate takes their text).
  auto hits = std::make_shared<std::unordered_map<std::string, std::string>>();
  lq.id_only = [&summaries = ctx.summaries, hits](const store::RunRecord& r) {
    if (!is_finished(r.status)) return false;
    auto text = summaries.get(r.id);
    if (text) (*hits)[r.id] = std::move(*text);
    return text.has_value();
  };
  ctx.service.list(std::move(lq),
                   [&summaries = ctx.summaries, hits, done](service::Outcome<service::RunPage> page) {
                     if (!page.ok()) return done(problem_response(page.problem()));
                     Response r;
                     std::string& out = r.body;
                     out = "{\"runs\":[";
                     bool first = true;
                     for (const auto& v : page.value().runs) {
                       if (!first) out += ',';
                       first = false;
                       if (auto it = hits->find(v.record.id); it != hits->end()) {
                         out += it->second;
                         continue;
                       }
                       std::string text = dump_json(run_summary_json(v));
                       out += text;
                       if (is_finished(v.record.status)) summaries.put(v.record.id, std::move(text));
                     }
                     const auto& next = page.value().next_cursor;
                     out += "],\"next_cursor\":";
                     out += next ? dump_json(*next) : std::string("null");
                     out += '}';
                     done(std::move(r));
                   });
}

void get_run(ApiContext& ctx, const std::string& id, Done done) {
  if (auto body = ctx.finished.get(id)) {
    Response r;
    r.body = std::move(*body);
    return done(std::move(r));
  }
  ctx.service.get(id, [&finished = ctx.finished, done](service::Outcome<service::RunDetail> d) {
    if (!d.ok()) return done(problem_response(d.problem()));
    Response r = json_response(200, run_detail_json(d.value()));
    const auto& rec = d.value().run.record;
    if (is_finished(rec.status)) finished.put(rec.id, r.body);
    done(std::move(r));
  });
}

void delete_run(ApiContext& ctx, const std::string& id, Done done) {
  ctx.service.remove(id, [&ctx, id, done](service::Outcome<bool> d) {
    if (!d.ok()) return done(problem_response(d.problem()));
    ctx.finished.erase(id);
    ctx.summaries.erase(id);
    Response r;
    r.status = 204;
    r.content_type.clear();
    done(std::move(r));
  });
}

void cancel_run(ApiContext& ctx, const std::string& id, Done done) {
  ctx.service.cancel(id, [id, done](service::Outcome<RunStatus> c) {
    if (!c.ok()) return done(problem_response(c.problem()));
    done(json_response(202, {{"id", id}, {"status", "cancelling"}, {"links", run_links(id)}}));
  });
}

void send_command(ApiContext& ctx, const std::string& id, const Request& req, Done done) {
  engine::Command command;
  if (auto err = parse_command_body(req, command)) return done(std::move(*err));
  ctx.service.command(id, std::move(command), [done](service::Outcome<engine::CommandReply> r) {
    if (!r.ok()) return done(problem_response(r.problem()));
    const engine::CommandReply& a = r.value();
    if (a.ok) return done(json_response(200, reply_message(a)));
    Response p = problem(422, a.detail.empty() ? "command refused" : a.detail, "command-refused");
    json body = json::parse(p.body);
    body["id"] = a.id;
    p.body = dump_json(body);
    done(std::move(p));
  });
}

void compare_runs(ApiContext& ctx, const Request& req, Done done) {
  auto q = parse_query(req.query);
  if (!q) return done(query_escape_problem(req.query));
  const auto ids_text = query_value(*q, "ids");
  if (!ids_text || ids_text->empty()) return done(query_problem("ids", "give run ids, comma-separated"));
  std::vector<std::string> ids;
  std::size_t start = 0;
  while (start <= ids_text->size()) {
    std::size_t comma = ids_text->find(',', start);
    if (comma == std::string::npos) comma = ids_text->size();
    std::string one = ids_text->substr(start, comma - start);
    if (!one.empty()) ids.push_back(std::move(one));
    start = comma + 1;
  }
  if (ids.empty()) return done(query_problem("ids", "give run ids, comma-separated"));
  if (ids.size() > kMaxCompareIds)
    return done(query_problem(
        "ids", "at most " + std::to_string(kMaxCompareIds) + " runs, got " + std::to_string(ids.size())));
  ctx.service.compare(ids, [ids, done](service::Outcome<std::vector<store::RunRecord>> runs) {
    if (!runs.ok()) return done(problem_response(runs.problem()));
    done(json_response(200, compare_json(ids, runs.value())));
  });
}

/// A handler for /api/runs/{id}...: junk ids are a 404 at once.
template <class F>
Handler for_run(F f) {
  return [f = std::move(f)](const Request& req, const RouteParams& p, Done done) {
    const std::string& id = p["id"];
    if (!store::is_valid_run_id(id)) return done(no_such_run());
    f(id, req, std::move(done));
  };
}

}  // namespace

void add_run_routes(Router& router, ApiContext& ctx) {
  router.add("POST", "/api/runs", [&ctx](const Request& req, const RouteParams&, Done done) {
    create_run(ctx, req, std::move(done));
  });
  router.add("GET", "/api/runs", [&ctx](const Request& req, const RouteParams&, Done done) {
    list_runs(ctx, req, std::move(done));
  });
  router.add("GET", "/api/runs/{id}", for_run([&ctx](const std::string& id, const Request&, Done done) {
               get_run(ctx, id, std::move(done));
             }));
  router.add("DELETE", "/api/runs/{id}",
             for_run([&ctx](const std::string& id, const Request& req, Done done) {
               when_may_change(ctx, req, id, "delete", std::move(done),
                               [&ctx, id](Done d) { delete_run(ctx, id, std::move(d)); });
             }));
  router.add("POST", "/api/runs/{id}/cancel",
             for_run([&ctx](const std::string& id, const Request& req, Done done) {
               when_may_change(ctx, req, id, "cancel", std::move(done),
                               [&ctx, id](Done d) { cancel_run(ctx, id, std::move(d)); });
             }));
  router.add("POST", "/api/runs/{id}/commands",
             for_run([&ctx](const std::string& id, const Request& req, Done done) {
               when_may_change(ctx, req, id, "command", std::move(done),
                               [&ctx, id, req](Done d) { send_command(ctx, id, req, std::move(d)); });
             }));
  router.add("GET", "/api/compare", [&ctx](const Request& req, const RouteParams&, Done done) {
    compare_runs(ctx, req, std::move(done));
  });
}

}  // namespace octosim::http
