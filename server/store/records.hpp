#pragma once
/// The plain records the store reads and writes: a run, its events, its telemetry. Nothing here
/// knows the engine's types; the engine adapts its own to these.

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/run_status.hpp"

namespace octosim::store {

/// The one run status (core/run_status.hpp), as the store keeps it.
using octosim::is_finished;
using octosim::kAllRunStatuses;
using octosim::RunStatus;
using octosim::to_string;

/// One run, as stored. `id` is assigned by create_run when left empty.
struct RunRecord {
  std::string id;
  std::string name;
  std::string scenario;
  std::string controller;
  RunStatus status = RunStatus::queued;
  nlohmann::json config = nlohmann::json::object();  // the normalised run config
  double created_at = 0.0;                           // unix seconds; 0 = now, at create_run
  std::optional<double> started_at;
  std::optional<double> finished_at;
  double progress = 0.0;             // 0..1
  double sim_time = 0.0;             // simulated seconds reached
  std::optional<std::string> error;  // reason of a diverged/failed/cancelled/interrupted run
  std::string version;               // the build that ran it
  std::string git_commit;
  std::string config_hash;           // computed from `config` by create_run when left empty
  std::vector<std::string> columns;  // the telemetry column names
  std::string owner_id;              // the student who created it (students mode); "" = no owner
  std::string owner_name;            // their name then; "" with no owner
  // Read-only, maintained by the store:
  std::optional<nlohmann::json> metrics;    // present once finished with metrics
  std::optional<std::string> metrics_text;  // instead, when listed with raw_metrics
  std::int64_t telemetry_rows = 0;
  std::int64_t telemetry_bytes = 0;
  /// How many events of each kind the run has, only kinds it has ({} for none). Filled by
  /// list_runs (one query for the page); get_run leaves it empty: read events() instead.
  std::map<std::string, std::int64_t> event_counts;
};

struct EventRecord {
  double t = 0.0;    // simulation time [s]
  std::string kind;  // "fault", "variation", "gust", "setpoint", ...
  nlohmann::json detail = nlohmann::json::object();
};

/// Rows of n_cols doubles, row-major; column 0 is t. Stored bit-exact.
struct TelemetryChunk {
  std::vector<double> data;
  int n_cols = 0;

  std::size_t n_rows() const { return n_cols > 0 ? data.size() / static_cast<std::size_t>(n_cols) : 0; }
  bool empty() const { return data.empty(); }
  std::span<const double> row(std::size_t i) const {
    return {data.data() + i * static_cast<std::size_t>(n_cols), static_cast<std::size_t>(n_cols)};
  }
  void append_row(std::span<const double> r) { data.insert(data.end(), r.begin(), r.end()); }
};

/// What ends a run: status, why, its metrics and the last rows, committed together.
struct RunFinish {
  RunStatus status = RunStatus::completed;
  std::optional<std::string> reason;
  std::optional<nlohmann::json> metrics;
  TelemetryChunk final_chunk;      // may be empty
  std::optional<double> sim_time;  // simulated time reached, if known
};

struct TelemetryQuery {
  double t_from = -std::numeric_limits<double>::infinity();  // inclusive [s]
  double t_to = std::numeric_limits<double>::infinity();     // inclusive [s]
  std::size_t every = 1;  // keep rows 0, every, 2·every, ... of those in [t_from, t_to]
  /// When > 0, thin further (rows 0, k, 2k, ... with k = ceil(n / max_rows)) to at most
  /// max_rows rows: the WebSocket hello's history of at most 4000.
  std::size_t max_rows = 0;
};

/// Where a paged telemetry read stands: pass the same value to each read_telemetry_page call.
struct TelemetryPosition {
  std::int64_t next_seq = 0;  // the next chunk to read
  std::size_t in_range = 0;   // rows with t in [t_from, t_to] seen so far, for `every`
  bool done = false;          // no chunk left
};

struct ListQuery {
  std::optional<RunStatus> status;
  std::optional<std::string> owner;  // only this owner's runs (RunRecord::owner_id)
  int limit = 50;                    // clamped to [1, 1000]
  std::string cursor;                // next_cursor of the previous page, "" for the first; else a run id
  bool with_config = true;           // false: RunRecord::config left empty (a list does not show it)
  bool raw_metrics = false;          // true: RunRecord::metrics_text holds the JSON text, metrics unparsed
  /// When set, a run for which it returns true (given its id and status) comes back with only
  /// those two: the caller already has the rest (a finished run's list entry never changes).
  std::function<bool(const RunRecord&)> id_only;
};

struct ListPage {
  std::vector<RunRecord> runs;             // newest first
  std::optional<std::string> next_cursor;  // absent on the last page
};

enum class DeleteResult { deleted, not_found, not_finished };

struct RetentionPolicy {
  std::int64_t max_runs = 0;   // 0 = no limit
  std::int64_t max_bytes = 0;  // database size without free pages; 0 = no limit
  bool enabled() const { return max_runs > 0 || max_bytes > 0; }
};

struct RetentionResult {
  std::vector<std::string> deleted;  // oldest first
  std::int64_t used_bytes = 0;       // afterwards
};

}  // namespace octosim::store
