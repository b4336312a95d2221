#include "http/api.hpp"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <memory>

#include "http/openapi.hpp"
#include "http/problem.hpp"
#include "http/run_views.hpp"

namespace octosim::http {

namespace {

Response method_not_allowed(const std::string& allow) {
  Response r = problem(405, "allowed: " + allow, "method-not-allowed");
  r.set_header("Allow", allow);
  return r;
}

// In a lab class the per-address limit is a ceiling for a whole class behind one address (a
// school's NAT): each student has their own limits (StudentLimits).
double address_scale(const ApiOptions& o) {
  return o.students ? std::max(1.0, o.students_per_address) : 1.0;
}

}  // namespace

// --- FinishedRunCache --------------------------------------------------------------------------

std::optional<std::string> FinishedRunCache::get(const std::string& id) const {
  std::lock_guard lock(mu_);
  auto it = bodies_.find(id);
  if (it == bodies_.end()) return std::nullopt;
  return it->second;
}

void FinishedRunCache::put(const std::string& id, std::string body) {
  if (body.size() > max_bytes_ / 4) return;  // one body never takes most of the cache
  std::lock_guard lock(mu_);
  const std::size_t size = body.size();
  if (!bodies_.emplace(id, std::move(body)).second) return;
  order_.push_back(id);
  bytes_ += size;
  while (bytes_ > max_bytes_ && !order_.empty()) {
    if (auto it = bodies_.find(order_.front()); it != bodies_.end()) {
      bytes_ -= it->second.size();
      bodies_.erase(it);
    }
    order_.pop_front();
  }
}

void FinishedRunCache::erase(const std::string& id) {
  std::lock_guard lock(mu_);
  if (auto it = bodies_.find(id); it != bodies_.end()) {
    bytes_ -= it->second.size();
    bodies_.erase(it);  // its order_ entry goes when it comes round, harmlessly
  }
}

std::size_t FinishedRunCache::bytes() const {
  std::lock_guard lock(mu_);
  return bytes_;
}

// --- Api ---------------------------------------------------------------------------------------

Api::Api(ApiOptions options, service::RunService& service, ServerMetrics& metrics, std::string version,
         service::SweepService* sweeps)
    : options_(std::move(options)),
      access_(options_),
      service_(service),
      metrics_(metrics),
      limiter_(options_.run_rate * address_scale(options_), options_.run_burst * address_scale(options_)),
      student_limits_(options_.student_live_runs, options_.student_runs_per_minute),
      files_(options_.web_root),
      openapi_text_(dump_json(openapi_document(version))),
      finished_(options_.finished_cache_bytes),
      summaries_(options_.summary_cache_bytes),
      lessons_(service::load_lessons(options_.lessons_dir)),
      ctx_{options_,        access_,   service_,   metrics_,     limiter_,
           student_limits_, finished_, summaries_, openapi_text_} {
  add_meta_routes(router_, ctx_);
  add_run_routes(router_, ctx_);
  add_telemetry_routes(router_, ctx_);
  add_internals_routes(router_, ctx_);
  add_metrics_routes(router_, ctx_);
  add_class_routes(router_, ctx_);
  if (sweeps) add_sweep_routes(router_, ctx_, *sweeps);
  add_session_routes(router_, ctx_);
  add_lesson_routes(router_, lessons_);
  router_.add("GET", "/api/runs/{id}/stream", [](const Request&, const RouteParams&, Done done) {
    done(problem(426, "this is a WebSocket endpoint: send an Upgrade request", "upgrade-required"));
  });
}

Api::~Api() = default;

bool Api::authorized(const Request& req) const {
  return options_.token.empty() || access_.caller(req).teacher();
}

void Api::handle(const Request& req, Done done) {
  // Every answer, now or later, carries the CORS headers an allowed Origin needs.
  if (auto origin = cors_origin(req)) {
    done = [origin = *origin, done = std::move(done)](Response r) {
      r.set_header("Access-Control-Allow-Origin", origin);
      r.set_header("Vary", "Origin");
      done(std::move(r));
    };
  }
  const std::string& m = req.method;
  if (m == "OPTIONS") {
    Response r;
    r.status = 204;
    r.content_type.clear();
    if (cors_origin(req)) {
      r.set_header("Access-Control-Allow-Methods", "GET, HEAD, POST, DELETE, OPTIONS");
      r.set_header("Access-Control-Allow-Headers", "Content-Type, Authorization, Accept-Encoding");
      r.set_header("Access-Control-Max-Age", "600");
    } else {
      r.set_header("Allow", "GET, HEAD, POST, DELETE, OPTIONS");
    }
    return done(std::move(r));
  }
  const bool api = req.path == "/api" || req.path.starts_with("/api/") || req.path == "/metrics";
  if (!api) {
    if (m != "GET" && m != "HEAD") return done(method_not_allowed("GET, HEAD"));
    return done(files_.serve(req));
  }
  const bool writes = m == "POST" || m == "DELETE" || m == "PUT" || m == "PATCH";
  // POST and DELETE /api/session give and take an identity: they need none. In a lab class a
  // student's writes reach the routes, which check what is theirs; the rest need the token.
  if (writes && req.path != "/api/session") {
    if (auto refused = access_.may_create(access_.caller(req))) return done(to_problem(*refused));
  }
  Router::Match match = router_.match(m, req.path);
  if (!match.handler) {
    if (!match.allow.empty()) return done(method_not_allowed(match.allow));
    return done(problem(404, "no such API endpoint", "not-found"));
  }
  // Answered once: a handler that throws is answered 500 unless it already answered.
  struct Once {
    Done done;
    std::atomic<bool> used{false};
    void operator()(Response r) {
      if (!used.exchange(true)) done(std::move(r));
    }
  };
  auto once = std::make_shared<Once>();
  once->done = std::move(done);
  try {
    (*match.handler)(req, match.params, [once](Response r) { (*once)(std::move(r)); });
  } catch (const std::exception& e) {
    std::fprintf(stderr, "octosim serve: %s %s: %s\n", req.method.c_str(), req.path.c_str(), e.what());
    (*once)(problem(500, "internal error", "internal"));
  }
}

}  // namespace octosim::http
