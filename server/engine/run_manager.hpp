#pragma once
/// The live runs of a server: a pool of worker threads that advances many runs in chunks of
/// steps, a bounded queue of waiting runs, live commands, and telemetry fan-out to viewers.
///
/// Threads: `workers` threads run one Asio io_context. Each run has its own strand, so its
/// chunks never overlap and its Simulation needs no lock. A chunk advances up to a few
/// milliseconds of work, then re-posts itself (fair sharing) or, for a paced run, waits on a
/// timer without holding a thread. Commands are posted to the run's strand and applied at the
/// next control step. Frames are built once per run at `stream_hz` and handed to every viewer;
/// a viewer that cannot keep up drops frames itself (StreamSubscriber), never slowing the run.

#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "config/run_config.hpp"
#include "engine/command.hpp"
#include "engine/simulation.hpp"

namespace octosim::engine {

struct EngineOptions {
  int workers = 0;          // 0: the number of cores
  int max_active = 0;       // runs advanced at once; 0: 4 × workers
  int max_queued = 64;      // runs waiting beyond max_active; more → queue full
  int history_rows = 4000;  // rows in a late viewer's hello
};

/// Final states the engine reports (the store adds queued, failed by crash, interrupted).
enum class LiveStatus { queued, running, paused, completed, diverged, cancelled, failed, interrupted };
const char* live_status_name(LiveStatus s);

/// Persistence hooks, called from worker threads in order per run. Must not block for long
/// (post to a writer thread). Rows are flat row-major, `n_cols` doubles each.
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  virtual void on_started(const std::string& id) = 0;
  virtual void on_rows(const std::string& id, std::vector<double> rows, int n_cols) = 0;
  virtual void on_event(const std::string& id, const FlightEvent& e) = 0;
  virtual void on_progress(const std::string& id, double progress, double sim_time) = 0;
  /// Rows recorded since the last on_rows come with the end, so they commit together.
  virtual void on_finished(const std::string& id, LiveStatus status, const std::string& reason,
                           const nlohmann::json& metrics, std::vector<double> final_rows, int n_cols,
                           double sim_time) = 0;
};

/// What a stream message is, so that a viewer's queue can tell what it may drop.
enum class MessageKind { hello, frame, event, ack, error, end };

/// One JSON text message of the stream, serialized once and shared by all viewers.
struct StreamMessage {
  MessageKind kind;
  std::shared_ptr<const std::string> text;
  /// Only frames may be dropped by a slow viewer; hello, events, acks and end may not.
  bool droppable() const { return kind == MessageKind::frame; }
};

/// A viewer of one run (a WebSocket session). deliver() is called from worker threads; it must
/// return at once (queue, and drop the oldest droppable message if full).
class StreamSubscriber {
 public:
  virtual ~StreamSubscriber() = default;
  virtual void deliver(StreamMessage message) = 0;
};

struct RunSnapshot {
  std::string id;
  LiveStatus status;
  double sim_time;
  double progress;  // 0..1
  double pace;
  std::vector<FlightEvent> events;
};

struct EngineStats {
  int queued = 0;
  int active = 0;
  int busy_workers = 0;
  int workers = 0;
  double steps_per_second = 0.0;  // control steps, recent average over all runs
  std::uint64_t total_steps = 0;
  int viewers = 0;
};

enum class SubmitResult { accepted, queue_full, duplicate };

class RunManager {
 public:
  RunManager(const EngineOptions& options, RunObserver* observer);
  ~RunManager();  // shutdown()
  RunManager(const RunManager&) = delete;
  RunManager& operator=(const RunManager&) = delete;

  /// Whether a submit would be accepted now (for a 503 before anything is stored).
  bool can_accept() const;
  /// Starts (or queues) a run under the given id with a validated config.
  SubmitResult submit(const std::string& id, const config::RunConfig& config);
  /// Cancels a queued or running run; false when it is not live.
  bool cancel(const std::string& id);
  /// Applies a command at the run's next control step; `reply` gets the ack
  /// {"type":"ack","id":..,"t":..} or {"type":"error","id":..,"detail":..} (MessageKind ack or
  /// error), from a worker
  /// thread. False (and no reply) when the run is not live.
  bool command(const std::string& id, Command cmd, std::function<void(const nlohmann::json&)> reply);
  /// Adds a viewer to a live run: it gets hello (with the history so far), then frames,
  /// events, acks and end. False when the run is not live (read it from the store instead).
  bool subscribe(const std::string& id, std::shared_ptr<StreamSubscriber> viewer);
  void unsubscribe(const std::string& id, const StreamSubscriber* viewer);

  std::optional<RunSnapshot> snapshot(const std::string& id) const;
  std::vector<std::string> live_ids() const;
  EngineStats stats() const;

  /// Stops everything: live runs end as `interrupted` (reported to the observer), threads join.
  void shutdown();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace octosim::engine
