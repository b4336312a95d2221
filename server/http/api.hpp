#pragma once
/// The REST routes of PRODUCT.md ("REST API"), /metrics, /api/openapi.json and the static
/// dashboard, over plain Request/Response values (no Beast here). Errors are problem+json.
///
/// handle() answers most requests before it returns; POST /api/runs/{id}/commands answers
/// when the engine replies, from a worker thread: `done` must be safe to call from any thread.

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/run_manager.hpp"
#include "http/http_types.hpp"
#include "http/rate_limiter.hpp"
#include "http/server_metrics.hpp"
#include "http/static_files.hpp"
#include "store/store.hpp"

namespace octosim::http {

struct ServiceOptions {
  std::string version = "0";
  std::string git_commit = "unknown";
  double run_rate = 10.0;                         // POST /api/runs per second per client; 0: no limit
  double run_burst = 30.0;                        // bucket size
  std::string token;                              // non-empty: POST/DELETE need Authorization: Bearer <token>
  std::vector<std::string> allow_origins;         // extra origins for WebSocket and CORS
  std::filesystem::path web_root;                 // static files; missing: a placeholder page
  int history_rows = 4000;                        // rows of a stored run's hello
  std::size_t max_telemetry_values = 16'000'000;  // per telemetry response (rows × columns)
  int retry_after_s = 2;                          // Retry-After of a 503 (queue full)
};

class Api {
 public:
  using Done = std::function<void(Response)>;

  Api(ServiceOptions options, engine::RunManager& runs, store::Store& store, ServerMetrics& metrics);
  ~Api();

  void handle(const Request& req, Done done);

  /// With --token: whether the request carries "Authorization: Bearer <token>" (or, for a
  /// WebSocket upgrade, ?token=). Always true without a token.
  bool authorized(const Request& req) const;
  /// Whether a browser Origin may open a WebSocket: none (not a browser), the server's own
  /// (http(s)://<Host>), or one of allow_origins.
  bool origin_allowed(const Request& req) const;
  /// The Origin to echo in Access-Control-Allow-Origin, when it is in allow_origins.
  std::optional<std::string> cors_origin(const Request& req) const;

  engine::RunManager& runs() { return runs_; }
  store::Store& store() { return store_; }
  ServerMetrics& metrics() { return metrics_; }
  const ServiceOptions& options() const { return options_; }

 private:
  Response route(const Request& req, Done& done, bool& deferred);
  Response health();
  Response scenarios();
  Response controllers();
  Response create_run(const Request& req);
  Response list_runs(const Request& req);
  Response get_run(const std::string& id);
  Response telemetry(const std::string& id, const Request& req);
  Response command(const std::string& id, const Request& req, Done& done, bool& deferred);
  Response cancel(const std::string& id);
  Response delete_run(const std::string& id);
  Response compare(const Request& req);
  Response prometheus();
  Response openapi();

  ServiceOptions options_;
  engine::RunManager& runs_;
  store::Store& store_;
  ServerMetrics& metrics_;
  RateLimiter limiter_;
  StaticFiles files_;
  std::string openapi_text_;  // built once
};

}  // namespace octosim::http
