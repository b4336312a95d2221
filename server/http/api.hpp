#pragma once
/// http: the REST API, /metrics and the dashboard's static files over plain Request/Response
/// values (no Beast here): the route table, the edge's checks (token, CORS, rate limit) and
/// the handlers, grouped by resource in *_routes.cpp. Handlers hand their work to the run
/// service and answer when it replies; nothing here blocks the I/O thread that calls handle().
/// Errors are problem+json.

#include <deque>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "http/access.hpp"
#include "http/http_types.hpp"
#include "http/rate_limiter.hpp"
#include "http/router.hpp"
#include "http/server_metrics.hpp"
#include "http/static_files.hpp"
#include "http/student_limits.hpp"
#include "service/lesson_catalogue.hpp"
#include "service/run_service.hpp"
#include "service/sweep_service.hpp"

namespace octosim::http {

struct ApiOptions {
  double run_rate = 10.0;   // POST /api/runs per second per client; 0: no limit
  double run_burst = 30.0;  // bucket size
  std::string token;        // non-empty: writes need Authorization: Bearer <token>
  // A lab class (http/access.hpp), with the token as the teacher's:
  bool students = false;                          // students identify (POST /api/session) and own their runs
  int student_live_runs = 3;                      // a student's runs queued or flying at once (0: no limit)
  int student_runs_per_minute = 10;               // runs a student creates per minute (0: no limit)
  double students_per_address = 100;              // the per-address limit is run_rate (and burst) × this
  double student_cookie_max_age_s = 7 * 86400.0;  // an identity's life: a school week
  std::string student_key;                        // the cookies' HMAC key (serve keeps it in the database)
  std::vector<std::string> allow_origins;         // extra origins for WebSocket and CORS
  std::filesystem::path web_root;                 // static files; missing: a placeholder page
  std::filesystem::path lessons_dir;              // lesson files (lessons/README.md); missing: none
  std::size_t finished_cache_bytes = 32u << 20;   // GET /api/runs/{id} bodies of finished runs
  std::size_t summary_cache_bytes = 8u << 20;     // their list entries
};

/// Bodies of finished runs' GET /api/runs/{id}, which no longer change: bounded in bytes, the
/// oldest out first; safe from any thread.
class FinishedRunCache {
 public:
  explicit FinishedRunCache(std::size_t max_bytes) : max_bytes_(max_bytes) {}
  std::optional<std::string> get(const std::string& id) const;
  void put(const std::string& id, std::string body);
  void erase(const std::string& id);
  std::size_t bytes() const;

 private:
  std::size_t max_bytes_;
  mutable std::mutex mu_;
  std::unordered_map<std::string, std::string> bodies_;
  std::deque<std::string> order_;
  std::size_t bytes_ = 0;
};

/// What the resource handlers share.
struct ApiContext {
  const ApiOptions& options;
  const Access& access;
  service::RunService& service;
  ServerMetrics& metrics;
  RateLimiter& limiter;
  StudentLimits& student_limits;
  FinishedRunCache& finished;   // GET /api/runs/{id} bodies
  FinishedRunCache& summaries;  // a finished run's entry in GET /api/runs
  const std::string& openapi_text;
};

void add_run_routes(Router& router, ApiContext& ctx);        // runs_routes.cpp
void add_telemetry_routes(Router& router, ApiContext& ctx);  // telemetry_routes.cpp
void add_internals_routes(Router& router, ApiContext& ctx);  // internals_routes.cpp
void add_meta_routes(Router& router, ApiContext& ctx);       // meta_routes.cpp
void add_metrics_routes(Router& router, ApiContext& ctx);    // metrics_routes.cpp
void add_class_routes(Router& router, ApiContext& ctx);      // class_routes.cpp
void add_sweep_routes(Router& router, ApiContext& ctx, service::SweepService& sweeps);  // sweeps_routes.cpp
void add_session_routes(Router& router, ApiContext& ctx);                               // session_routes.cpp
void add_lesson_routes(Router& router, const service::LessonCatalogue& catalogue);      // lessons_routes.cpp

class Api {
 public:
  /// Without `sweeps`, the /api/sweeps routes are not there.
  Api(ApiOptions options, service::RunService& service, ServerMetrics& metrics, std::string version,
      service::SweepService* sweeps = nullptr);
  ~Api();

  /// Answers a request through `done`, now or later, from any thread.
  void handle(const Request& req, Done done);

  /// With a token: whether the request carries "Authorization: Bearer <token>". Always true
  /// without a token.
  bool authorized(const Request& req) const;
  /// Whether a browser Origin may open a WebSocket: none (not a browser), the server's own
  /// (http(s)://<Host>), or one of allow_origins.
  bool origin_allowed(const Request& req) const { return access_.origin_allowed(req); }
  /// The Origin to echo in Access-Control-Allow-Origin, when it is in allow_origins.
  std::optional<std::string> cors_origin(const Request& req) const { return access_.cors_origin(req); }
  /// Who may do what (the mode, the caller, owners).
  const Access& access() const { return access_; }

  service::RunService& service() { return service_; }
  ServerMetrics& metrics() { return metrics_; }
  const ApiOptions& options() const { return options_; }
  /// The lessons read from lessons_dir at construction, and the files left out with why.
  const service::LessonCatalogue& lessons() const { return lessons_; }

 private:
  ApiOptions options_;
  Access access_;
  service::RunService& service_;
  ServerMetrics& metrics_;
  RateLimiter limiter_;
  StudentLimits student_limits_;
  StaticFiles files_;
  std::string openapi_text_;  // built once
  FinishedRunCache finished_;
  FinishedRunCache summaries_;
  service::LessonCatalogue lessons_;
  ApiContext ctx_;
  Router router_;
};

}  // namespace octosim::http
