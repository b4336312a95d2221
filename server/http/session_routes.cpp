// The session resource: who this browser is to the server. GET /api/session (every mode: the
// mode and the caller's identity), POST /api/session {"name"} (a lab class: a new identity, or
// the same one with a new name) and DELETE /api/session (the cookie cleared).
#include <chrono>
#include <nlohmann/json.hpp>

#include "http/api.hpp"
#include "http/api_support.hpp"
#include "http/problem.hpp"
#include "identity/student_cookie.hpp"

namespace octosim::http {

using nlohmann::json;

namespace {

json identity_json(const Caller& c) {
  if (c.teacher()) return {{"kind", "teacher"}};
  if (c.student()) return {{"kind", "student"}, {"id", c.id}, {"name", c.name}};
  return nullptr;
}

json session_json(const ApiContext& ctx, const Caller& c) {
  json out = {{"mode", to_string(ctx.access.mode())}, {"identity", identity_json(c)}};
  if (ctx.access.students())
    out["limits"] = {{"live_runs", ctx.options.student_live_runs},
                     {"runs_per_minute", ctx.options.student_runs_per_minute}};
  return out;
}

double unix_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

void get_session(ApiContext& ctx, const Request& req, Done done) {
  done(json_response(200, session_json(ctx, ctx.access.caller(req))));
}

void post_session(ApiContext& ctx, const Request& req, Done done) {
  if (!ctx.access.students())
    return done(problem(409,
                        std::string("this server is not a lab class (octosim serve --students): it is in ") +
                            to_string(ctx.access.mode()) + " mode, where runs have no owners",
                        "not-a-class"));
  // Another site's page may not give this browser an identity (nor read one: the cookie is
  // HttpOnly and SameSite=Strict).
  if (!ctx.access.origin_allowed(req))
    return done(problem(403, "this Origin may not ask for an identity here", "forbidden-origin"));
  // Identities are cheap to make: they share the per-address ceiling with the runs.
  if (ctx.limiter.enabled()) {
    const auto d = ctx.limiter.take(req.client);
    if (!d.allowed) {
      Response r = problem(429, "too many requests from this address; retry later", "rate-limited");
      r.set_header("Retry-After", std::to_string(d.retry_after_s));
      return done(std::move(r));
    }
  }
  json doc;
  if (auto err = parse_body(req, doc)) return done(std::move(*err));
  if (!doc.is_object())
    return done(problem(400, "the body must be a JSON object: {\"name\": \"your name\"}", "invalid-session",
                        {{"", "must be an object"}}));
  for (const auto& [key, value] : doc.items())
    if (key != "name") {
      const std::string pointer = (json::json_pointer() / key).to_string();
      return done(problem(400, pointer + ": unknown field (the session takes only name)", "invalid-session",
                          {{pointer, "unknown field (the session takes only name)"}}));
    }
  const auto name = doc.find("name");
  if (name == doc.end() || !name->is_string())
    return done(problem(400, "/name: must be a string of 1 to 40 characters", "invalid-session",
                        {{"/name", "must be a string of 1 to 40 characters"}}));
  std::string why;
  auto normal = identity::normalize_student_name(name->get<std::string>(), &why);
  if (!normal) return done(problem(400, "/name: " + why, "invalid-session", {{"/name", why}}));
  // A student who already has an identity keeps its id (their runs stay theirs) under the new name.
  const Caller before = ctx.access.caller(req);
  identity::StudentIdentity who{before.student() ? before.id : identity::new_student_id(), std::move(*normal),
                                unix_now()};
  Caller after;
  after.kind = Caller::Kind::student;
  after.id = who.id;
  after.name = who.name;
  Response r = json_response(before.student() ? 200 : 201, session_json(ctx, after));
  r.set_header("Set-Cookie", ctx.access.set_cookie(who));
  done(std::move(r));
}

void delete_session(ApiContext& ctx, Done done) {
  Response r;
  r.status = 204;
  r.content_type.clear();
  r.set_header("Set-Cookie", ctx.access.clear_cookie());
  done(std::move(r));
}

}  // namespace

void add_session_routes(Router& router, ApiContext& ctx) {
  router.add("GET", "/api/session", [&ctx](const Request& req, const RouteParams&, Done done) {
    get_session(ctx, req, std::move(done));
  });
  router.add("POST", "/api/session", [&ctx](const Request& req, const RouteParams&, Done done) {
    post_session(ctx, req, std::move(done));
  });
  router.add("DELETE", "/api/session",
             [&ctx](const Request&, const RouteParams&, Done done) { delete_session(ctx, std::move(done)); });
}

}  // namespace octosim::http
