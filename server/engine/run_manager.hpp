#pragma once
/// The live runs of a server, the facade the rest of the server uses. It wires three parts:
/// - RunScheduler (run_scheduler.hpp): the `max_active` slots and the bounded queue;
/// - LiveRun (live_run.hpp): each run's Simulation advanced in chunks on its own strand, by a
///   pool of `workers` threads running one Asio io_context, paced, commanded, cancelled;
/// - TelemetryFanout (telemetry_fanout.hpp): each run's viewers, history and frames.
/// Messages are written by the StreamEncoder it is given (the wire format is not the engine's).
///
/// A run lives here from submit() until its end has been delivered to its viewers and the
/// observer; then subscribe() and snapshot() answer false / nullopt (read it from the store).

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "config/run_config.hpp"
#include "engine/command.hpp"
#include "engine/run_observer.hpp"
#include "engine/simulation.hpp"
#include "engine/stream_encoder.hpp"
#include "engine/telemetry_fanout.hpp"

namespace octosim::engine {

struct EngineOptions {
  int workers = 0;          // 0: the number of cores
  int max_active = 0;       // runs advanced at once; 0: 4 × workers
  int max_queued = 64;      // runs waiting beyond max_active; more → queue full
  int history_rows = 4000;  // rows in a late viewer's hello
};

struct EngineStats {
  int queued = 0;
  int active = 0;  // runs holding a slot
  int busy_workers = 0;
  int workers = 0;
  double steps_per_second = 0.0;  // control steps, recent average over all runs
  std::uint64_t total_steps = 0;
  int viewers = 0;
  std::uint64_t background_tasks = 0;  // post_task()s run (a sweep's flights)
};

enum class SubmitResult { accepted, queue_full, duplicate };

class RunManager {
 public:
  /// `encoder` and `observer` (may be null) must outlive the manager.
  RunManager(const EngineOptions& options, const StreamEncoder& encoder, RunObserver* observer);
  ~RunManager();  // shutdown()
  RunManager(const RunManager&) = delete;
  RunManager& operator=(const RunManager&) = delete;

  /// Whether a submit would be accepted now (for a 503 before anything is stored).
  bool can_accept() const;
  /// Starts (or queues) a run under the given id with a validated config.
  SubmitResult submit(const std::string& id, const config::RunConfig& config);
  /// Cancels a queued or running run; false when it is not live.
  bool cancel(const std::string& id);
  /// Applies a command at the run's next control step; `reply` gets the ack or the refusal,
  /// from a worker thread. False (and no reply) when the run is not live.
  bool command(const std::string& id, Command cmd, std::function<void(const CommandReply&)> reply);
  /// Adds a viewer to a live run: it gets hello (with the history so far), then frames,
  /// events and end. False when the run is not live (read it from the store instead).
  bool subscribe(const std::string& id, std::shared_ptr<StreamSubscriber> viewer);
  void unsubscribe(const std::string& id, const StreamSubscriber* viewer);
  /// A subscribed viewer's wish for one axis's internals (nullopt: none): false when the run
  /// is not live.
  bool set_internals(const std::string& id, const StreamSubscriber* viewer,
                     std::optional<control::Axis> axis);

  /// Runs `task` on one of the worker threads, in turn with the runs' chunks (FIFO): how
  /// background work such as a sweep's flights shares the pool with interactive runs. Keep a
  /// task short (one flight), since a run's next chunk may wait for it. False (and `task`
  /// dropped) once shutdown() has begun.
  bool post_task(std::function<void()> task);

  std::optional<RunSnapshot> snapshot(const std::string& id) const;
  /// Every live run's track (TelemetryFanout::track), in id order: one lock per run, each held
  /// for the points it copies.
  std::vector<LiveTrack> tracks(double window, std::size_t max_points) const;
  std::vector<std::string> live_ids() const;
  EngineStats stats() const;

  /// Stops everything: live and queued runs end as `interrupted` (reported to the observer),
  /// threads join.
  void shutdown();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace octosim::engine
