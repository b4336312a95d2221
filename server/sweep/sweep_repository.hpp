#pragma once
/// Sweeps and their flights in SQLite (db/002_sweeps.sql), over one store::Database connection,
/// as store::RunRepository keeps runs: single-threaded like its connection, every write one
/// transaction (a savepoint inside an open one), values only through bound parameters.
///
/// A flight is identified by (sweep, case_index, controller_index): inserting one that is
/// already there changes nothing (INSERT OR IGNORE), which makes resuming a shard and merging
/// shards idempotent.

#include <cstdint>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/run_status.hpp"
#include "store/database.hpp"
#include "store/run_repository.hpp"

namespace octosim::sweep {

/// How a flight ended: it completed, diverged or was grounded (results, like a run's `diverged`
/// and `grounded`), or crashed (an exception: it could not be flown; the message is its error).
enum class FlightStatus { completed, diverged, grounded, crashed };
const char* to_string(FlightStatus s);
std::optional<FlightStatus> parse_flight_status(std::string_view name);

/// One sweep, or one shard of it, as stored.
struct SweepRecord {
  std::string id;  // assigned by create_sweep when empty (store::new_run_id())
  std::string name;
  nlohmann::json spec = nlohmann::json::object();  // normalised
  std::string spec_hash;
  RunStatus status = RunStatus::queued;  // queued, running, completed, cancelled, failed, interrupted
  double created_at = 0.0;               // 0: now, at create_sweep
  std::optional<double> started_at;
  std::optional<double> finished_at;
  int shard_index = 0;
  int shard_count = 1;
  std::int64_t n_cases = 0;        // of the whole sweep
  std::int64_t n_flights = 0;      // of the whole sweep
  std::int64_t shard_flights = 0;  // this shard's
  std::optional<std::string> error;
  std::string version;
  std::string git_commit;
  std::string owner_id;    // the student who created it (students mode); "" = no owner
  std::string owner_name;  // their name then
  // Read-only:
  std::int64_t flights_recorded = 0;
};

struct FlightRecord {
  std::int64_t case_index = 0;
  int controller_index = 0;
  nlohmann::json params = nlohmann::json::object();  // pointer -> value
  nlohmann::json config = nlohmann::json::object();  // the run config document
  std::optional<std::string> run_id;                 // kept telemetry
  FlightStatus status = FlightStatus::completed;
  bool success = false;
  double sim_time = 0.0;
  std::vector<std::optional<double>> metrics;  // in the spec's metric order; nullopt: undefined
  std::optional<std::string> error;
};

/// A sweep's recorded flights by outcome.
struct FlightCounts {
  std::int64_t completed = 0, diverged = 0, grounded = 0, crashed = 0;
  std::int64_t successes = 0;  // of the completed
  std::int64_t recorded() const { return completed + diverged + grounded + crashed; }
};

/// What set_status does to a sweep's times. A sweep's elapsed time is finished_at − started_at,
/// so only flying moves them: a run that finds every flight recorded, and a merge or an import
/// that adds none, leave them as they were.
enum class Timing {
  now,   // started_at set when it first runs; finished_at now when final, cleared when it runs again
  keep,  // neither moves; a final sweep that has no finished_at yet (its process was killed) gets now
};

struct FlightQuery {
  /// Sort by this metric (its index in the spec's metrics), undefined values last, then by
  /// case and controller; nullopt: by case, then controller.
  std::optional<int> sort_metric;
  bool descending = false;
  std::optional<int> controller;  // only this controller's flights
  std::optional<FlightStatus> status;
  /// Only cases from this one on (for reading a growing sweep page after page by case; with
  /// no sort_metric).
  std::optional<std::int64_t> from_case;
  int limit = 50;  // clamped to [1, 1000]
  std::int64_t offset = 0;
  bool with_config = false;  // FlightRecord::config read too
};

struct FlightPage {
  std::vector<FlightRecord> flights;
  std::int64_t total = 0;  // flights matching the filters
};

class SweepRepository {
 public:
  explicit SweepRepository(store::Database& db, store::Clock clock = store::unix_now)
      : db_(db), clock_(std::move(clock)) {}

  store::Database& database() { return db_; }

  /// Inserts a sweep; fills id, created_at and spec_hash (store::config_hash) when empty.
  std::string create_sweep(SweepRecord sweep);
  std::optional<SweepRecord> get_sweep(const std::string& id);
  /// Newest first.
  std::vector<SweepRecord> list_sweeps();
  /// The newest sweep of this spec and shard, if any.
  std::optional<SweepRecord> find_sweep(const std::string& spec_hash, int shard_index, int shard_count);
  /// Sets the status and the error (none: cleared); started_at when it first becomes running,
  /// finished_at when it becomes final (cleared when it runs again). False: no such sweep.
  bool set_status(const std::string& id, RunStatus status, std::optional<std::string> error = std::nullopt,
                  Timing timing = Timing::now);
  /// Sets started_at and finished_at as given (a merge: the span of the flights it brought).
  bool set_times(const std::string& id, std::optional<double> started_at, std::optional<double> finished_at);
  /// Deletes a sweep, its flights, their metric values and the runs of their kept telemetry.
  bool delete_sweep(const std::string& id);

  /// Records a flight and its metric values (named by `metric_names`, the spec's metrics, for
  /// metrics_json). False when the flight was already recorded (nothing changes).
  bool insert_flight(const std::string& sweep_id, const FlightRecord& flight,
                     const std::vector<std::string>& metric_names);
  /// The same for many flights in one transaction (no savepoint each: SQLite journals every page
  /// a savepoint changes); returns how many were new.
  std::size_t insert_flights(const std::string& sweep_id, const std::vector<const FlightRecord*>& flights,
                             const std::vector<std::string>& metric_names);
  /// The recorded flights as case_index × n_controllers + controller_index, ascending.
  std::vector<std::int64_t> recorded_flights(const std::string& sweep_id, int n_controllers);
  std::int64_t count_flights(const std::string& sweep_id);
  std::map<FlightStatus, std::int64_t> count_by_status(const std::string& sweep_id);
  FlightCounts count_outcomes(const std::string& sweep_id);
  /// Every flight by case then controller, read in one statement (one snapshot); the record
  /// passed to `fn` is reused between calls.
  void for_each_flight(const std::string& sweep_id, const std::vector<std::string>& metric_names,
                       const std::function<void(const FlightRecord&)>& fn, bool with_config = false);
  FlightPage page_flights(const std::string& sweep_id, const std::vector<std::string>& metric_names,
                          const FlightQuery& query);
  /// One flight, with its config.
  std::optional<FlightRecord> get_flight(const std::string& sweep_id, std::int64_t case_index,
                                         int controller_index, const std::vector<std::string>& metric_names);
  /// The cases in [0, n_cases) with fewer than n_controllers flights recorded, ascending.
  std::vector<std::int64_t> incomplete_cases(const std::string& sweep_id, std::int64_t n_cases,
                                             int n_controllers);

 private:
  store::Database& db_;
  store::Clock clock_;
};

}  // namespace octosim::sweep
