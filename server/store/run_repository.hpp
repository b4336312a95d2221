#pragma once
/// Runs, their metrics, telemetry chunks and events, over one connection (db/001_init.sql).
///
/// A RunRepository is as single-threaded as its Database: the writer thread owns one over the
/// writer connection (StoreWriter), readers borrow one over a reader connection (ReaderPool).
/// Every write is one transaction (a savepoint when called inside an open one), so a reader
/// sees a call's effect whole or not at all. Misuse (bad chunk, final status to mark_running...)
/// throws std::invalid_argument; a state that forbids the change (finishing a finished run)
/// is a `false` return; SQLite failures throw StoreError.

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "store/database.hpp"
#include "store/records.hpp"

namespace octosim::store {

/// Seconds since the Unix epoch, as stored in created_at/started_at/finished_at.
using Clock = std::function<double()>;
double unix_now();

/// FNV-1a (64 bit, hex) of the config's compact JSON text: equal configs, equal hashes.
std::string config_hash(const nlohmann::json& config);

class RunRepository {
 public:
  explicit RunRepository(Database& db, Clock clock = unix_now) : db_(db), clock_(std::move(clock)) {}

  Database& database() { return db_; }

  // --- writes ----------------------------------------------------------------------------------

  /// Inserts a run (status queued unless given). Fills id (new_run_id()), created_at (now) and
  /// config_hash when empty; returns the id. Throws StoreError on a duplicate id.
  std::string create_run(RunRecord run);
  /// queued -> running, sets started_at. False when the run is not queued.
  bool mark_running(const std::string& run_id);
  /// Progress (clamped to 0..1) and simulated time of a running run. False when not running.
  bool update_progress(const std::string& run_id, double progress, double sim_time);
  /// Appends a chunk (its rows after those stored) to a queued or running run; returns the
  /// chunk's seq, or nullopt when the run is missing or finished. Throws
  /// std::invalid_argument when n_cols disagrees with the run's columns or earlier chunks,
  /// data is not whole rows, or t (column 0) is not finite and non-decreasing across rows.
  std::optional<std::int64_t> append_telemetry(const std::string& run_id, const TelemetryChunk& chunk);
  /// Records an event of a run. False when the run does not exist.
  bool add_event(const std::string& run_id, const EventRecord& event);
  /// Ends a queued or running run: the final chunk, the metrics, the status, the reason,
  /// finished_at (and progress 1 when completed) in ONE transaction. False when the run is
  /// missing or already finished (nothing is written). Throws std::invalid_argument when
  /// `finish.status` is queued or running.
  bool finish_run(const std::string& run_id, const RunFinish& finish);
  /// Removes a finished run and all its data. Refuses queued and running runs.
  DeleteResult delete_run(const std::string& run_id);
  /// At start: every queued or running run left by a previous process becomes interrupted
  /// (finished_at now, error "interrupted: the server stopped"). Returns how many.
  std::int64_t mark_unfinished_interrupted();
  /// Deletes the oldest finished runs (by id, i.e. creation) until at most max_runs runs remain
  /// and the database's used size is at most max_bytes, never a queued or running run, then
  /// (outside a transaction) releases free pages and checkpoints the WAL passively.
  RetentionResult enforce_retention(const RetentionPolicy& policy);

  // --- reads -----------------------------------------------------------------------------------

  std::optional<RunRecord> get_run(const std::string& run_id);
  std::optional<RunStatus> get_status(const std::string& run_id);
  /// The run's owner_id and owner_name ("" and "": none); nullopt when there is no such run.
  std::optional<std::pair<std::string, std::string>> get_owner(const std::string& run_id);
  /// Newest first; cursor-based: pass the page's next_cursor to get the following page. Each run
  /// read whole (not id_only) comes with its event_counts, from one query for the page.
  /// Throws std::invalid_argument when the cursor is not one this store could have issued.
  ListPage list_runs(const ListQuery& query);
  /// Rows with t in [t_from, t_to] in recording order, thinned to every `every`-th, one
  /// snapshot. Empty (n_cols from the run's columns) when there are none.
  TelemetryChunk read_telemetry(const std::string& run_id, const TelemetryQuery& query = {});
  /// The next rows of a paged read: whole chunks from `pos` on until at least `min_rows` rows
  /// are kept (or none are left), thinned like read_telemetry over the pages together. Each
  /// page is its own snapshot, so a download holds a page, not the run; rows recorded between
  /// pages are read too. Empty with pos.done once every chunk is read.
  TelemetryChunk read_telemetry_page(const std::string& run_id, const TelemetryQuery& query,
                                     TelemetryPosition& pos, std::size_t min_rows);
  /// The run's events by simulation time, then insertion order.
  std::vector<EventRecord> events(const std::string& run_id);
  /// Events of each kind of each of the runs, in one query: run id -> kind -> count. A run
  /// without events (or unknown) has no entry.
  std::map<std::string, std::map<std::string, std::int64_t>> event_counts(
      const std::vector<std::string>& run_ids);
  /// Number of runs of each status (every status present, 0 included).
  std::map<RunStatus, std::int64_t> count_by_status();
  std::int64_t count_runs();

 private:
  Database& db_;
  Clock clock_;
};

}  // namespace octosim::store
