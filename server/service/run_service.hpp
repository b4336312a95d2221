#pragma once
/// The run service: create, get, list, cancel, remove and compare runs, their events, their
/// telemetry as a pull of row batches, live commands, and open_stream(), which serves a live
/// run from the engine and a finished one from the store.
///
/// Threads: every call returns at once. Work that blocks (SQLite, waiting for the writer's
/// commit) runs on the service's own executor, and the answer comes to the callback there; the
/// callers (HTTP and WebSocket sessions on I/O threads) never wait. Answers that need neither
/// the store nor the writer (a live run's snapshot, engine stats) are plain calls.

#include <cstddef>
#include <functional>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "config/run_config.hpp"
#include "engine/internals.hpp"
#include "engine/run_manager.hpp"
#include "service/outcome.hpp"
#include "service/owner.hpp"
#include "service/run_recorder.hpp"
#include "store/store.hpp"

namespace octosim::service {

struct ServiceOptions {
  std::string version = "0";
  std::string git_commit = "unknown";
  int threads = 2;                                          // the executor's
  int history_rows = engine::EngineOptions{}.history_rows;  // a stored run's hello
  std::size_t telemetry_batch_rows = 2048;                  // rows per telemetry pull, at least
  int retry_after_s = 2;                                    // of a full queue
};

/// A run as stored, with the engine's view while it is live.
struct RunView {
  store::RunRecord record;
  std::optional<engine::RunSnapshot> live;  // while queued or running
};

struct RunDetail {
  RunView run;
  std::vector<store::EventRecord> events;  // stored events, or the live run's when it has more
};

struct RunPage {
  std::vector<RunView> runs;
  std::optional<std::string> next_cursor;
};

struct CreatedRun {
  std::string id;
  nlohmann::json config;  // normalised
  Owner owner;
};

/// A finished run's stream, read from the store: the record, its history thinned to
/// history_rows, its events. (A live run's stream comes from the engine.)
struct StoredStream {
  store::RunRecord record;
  store::TelemetryChunk history;
  std::vector<store::EventRecord> events;
};
struct OpenedStream {
  bool live = false;                   // the subscriber is subscribed to the live run
  std::optional<StoredStream> stored;  // else: the stored run, to send as hello and end
};

/// A run's internals at one control step (GET /api/runs/{id}/internals), by a re-flight of its
/// stored config.
struct RunInternals {
  engine::InternalsSnapshot snapshot;
  /// The t of the stored row the re-flight was checked against bit for bit: the last recorded
  /// at or before the step (rows are recorded every record_every steps). nullopt when that row
  /// is not in the store (yet: a live run's rows reach it within a quarter second).
  std::optional<double> checked_row_t;
};

/// A telemetry download in progress: the run's columns and where the read stands.
class TelemetryPull {
 public:
  const std::vector<std::string>& columns() const { return columns_; }
  const std::string& run_id() const { return run_id_; }

 private:
  friend class RunService;
  std::string run_id_;
  std::vector<std::string> columns_;
  store::TelemetryQuery query_;
  store::TelemetryPosition position_;
};
/// One batch of rows; `last` when no rows are left. From the executor's thread.
using RowsBatch = std::function<void(Outcome<store::TelemetryChunk> rows, bool last)>;

struct StatusCounts {
  std::map<RunStatus, std::int64_t> runs;
  store::WriterStats writer;
};

class RunService {
 public:
  template <class T>
  using Reply = std::function<void(Outcome<T>)>;

  RunService(ServiceOptions options, engine::RunManager& engine, store::Store& store, RunRecorder& recorder);
  ~RunService();  // waits for the store's pending finishes and the executor's work; stop the engine first
  RunService(const RunService&) = delete;
  RunService& operator=(const RunService&) = delete;

  /// `owner`: who the run is recorded as belonging to (empty: nobody).
  void create(config::RunConfig config, Owner owner, Reply<CreatedRun> reply);
  void create(config::RunConfig config, Reply<CreatedRun> reply) {
    create(std::move(config), Owner{}, std::move(reply));
  }
  /// The run's owner as stored (empty: none); not_found when there is no such run.
  void owner(std::string id, Reply<Owner> reply);
  void get(std::string id, Reply<RunDetail> reply);
  /// Records without their config, metrics as JSON text (RunRecord::metrics_text), with their
  /// event_counts (a live run's from the engine); a finished run for which query.id_only says
  /// so comes with only its id and status.
  void list(store::ListQuery query, Reply<RunPage> reply);
  /// Ids must be valid run ids; every one must exist (else not_found naming ids[i]).
  void compare(std::vector<std::string> ids, Reply<std::vector<store::RunRecord>> reply);
  void events(std::string id, Reply<std::vector<store::EventRecord>> reply);
  void cancel(std::string id, Reply<RunStatus> reply);  // the status it had: queued or running
  void remove(std::string id, Reply<bool> reply);
  /// The reply comes from the run (its ack, or its refusal: CommandReply::ok false), or the
  /// outcome is not_found / conflict when the run is not live.
  void command(std::string id, engine::Command command, Reply<engine::CommandReply> reply);

  /// Starts a telemetry download (not_found when there is no such run).
  void open_telemetry(std::string id, store::TelemetryQuery query,
                      Reply<std::shared_ptr<TelemetryPull>> reply);
  /// The next batch of at least telemetry_batch_rows rows (fewer at the end).
  void pull(std::shared_ptr<TelemetryPull> pull, RowsBatch batch);

  /// Subscribes `viewer` to the live run, or reads the finished run (waiting for a finishing
  /// run's commit rather than polling).
  void open_stream(std::string id, std::shared_ptr<engine::StreamSubscriber> viewer,
                   Reply<OpenedStream> reply);
  void close_stream(const std::string& id, const engine::StreamSubscriber* viewer);
  /// A live run's viewer asks for one axis's internals on its stream (nullopt: no more). The
  /// run's simulated time now, or nullopt when the run is not live. A plain call.
  std::optional<double> stream_internals(const std::string& id, const engine::StreamSubscriber* viewer,
                                         std::optional<control::Axis> axis);

  /// One axis's internals at the control step nearest t, by flying the run's stored config
  /// again to that step on the executor, and checking that the flight reproduces the stored
  /// row (RunInternals::checked_row_t). Refusals: not_found (no run), invalid naming `t` (t
  /// outside [0, the run's end]; a live run's end is its duration), conflict when a live run has
  /// not reached t yet or when the re-flight does not reproduce the stored telemetry.
  void internals(std::string id, control::Axis axis, double t, Reply<RunInternals> reply);

  void status_counts(Reply<StatusCounts> reply);
  engine::EngineStats engine_stats() const { return engine_.stats(); }
  bool accepting() const { return engine_.can_accept(); }
  /// The ids of the runs queued or flying now.
  std::vector<std::string> live_ids() const { return engine_.live_ids(); }
  /// Every live run's state and recent x-y track (engine::RunManager::tracks). A plain call.
  std::vector<engine::LiveTrack> live_tracks(double window, std::size_t max_points) const {
    return engine_.tracks(window, max_points);
  }
  const ServiceOptions& options() const { return options_; }

 private:
  struct Executor;
  template <class F>
  void run(F&& work);
  void read_stored_stream(const std::string& id, const Reply<OpenedStream>& reply);

  /// The re-flights of the last few internals asked for, kept to fly on from (a replay moves
  /// forward): at most kCursors, the most recent first. A request takes its run's cursor out
  /// while it flies (one flight per cursor at a time) and puts it back.
  static constexpr std::size_t kCursors = 4;
  std::unique_ptr<engine::ReflightCursor> take_cursor(const std::string& id, long long step);
  void keep_cursor(const std::string& id, std::unique_ptr<engine::ReflightCursor> cursor);
  std::mutex cursors_mu_;
  std::list<std::pair<std::string, std::unique_ptr<engine::ReflightCursor>>> cursors_;

  ServiceOptions options_;
  engine::RunManager& engine_;
  store::Store& store_;
  RunRecorder& recorder_;
  std::unique_ptr<Executor> executor_;
};

}  // namespace octosim::service
