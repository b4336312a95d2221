#pragma once
#include <deque>
#include <mutex>
#include <unordered_map>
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

/// A bounded cache of response bodies, oldest out first; safe from any thread.
class FinishedRunCache {
 public:
  explicit FinishedRunCache(std::size_t capacity = 512) : capacity_(capacity) {}
  std::optional<std::string> get(const std::string& id) const {
    std::lock_guard lock(mu_);
    auto it = bodies_.find(id);
    if (it == bodies_.end()) return std::nullopt;
    return it->second;
  }
  void put(const std::string& id, std::string body) {
    std::lock_guard lock(mu_);
    if (bodies_.emplace(id, std::move(body)).second) order_.push_back(id);
    while (order_.size() > capacity_) {
      bodies_.erase(order_.front());
      order_.pop_front();
    }
  }
  void erase(const std::string& id) {
    std::lock_guard lock(mu_);
    bodies_.erase(id);  // its order_ entry goes when it comes round, harmlessly
  }

 private:
  std::size_t capacity_;
  mutable std::mutex mu_;
  std::unordered_map<std::string, std::string> bodies_;
  std::deque<std::string> order_;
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
  /// GET /api/runs/{id} of finished runs, which no longer change: served without the store.
  FinishedRunCache finished_;
};

}  // namespace octosim::http
