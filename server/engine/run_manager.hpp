#pragma once
/// The live runs of a server, the facade the rest of the server uses. It wires three parts:
/// - RunScheduler (run_scheduler.hpp): admission by the CPU a run needs (paced runs by the
///   budget, batch runs and background chains by the `workers` batch slots), and the queue;
/// - CostModel (cost_model.hpp): what a paced run costs, learned from the runs flown;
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
#include "engine/chain_step.hpp"
#include "engine/command.hpp"
#include "engine/run_observer.hpp"
#include "engine/simulation.hpp"
#include "engine/stream_encoder.hpp"
#include "engine/telemetry_fanout.hpp"

namespace octosim::engine {

struct EngineOptions {
  int workers = 0;  // 0: the number of cores
  /// [cores] the paced runs may claim in all; 0: kUtilisation × workers (the rest of the CPU
  /// is left to the HTTP threads, the WebSocket viewers and the store's writer).
  double cpu_budget = 0.0;
  static constexpr double kUtilisation = 0.8;
  /// [CPU-seconds per simulated second at dt_control = 1 ms] what a paced run of a kind not yet
  /// measured is taken to cost. Thirty `paper` runs at pace 1 measure ≈ 0.009 each on two
  /// workers (the stepping ≈ 0.002, the rest frames and timer wake-ups); the prior is a little
  /// above, so that the first runs of a kind cannot overfill the budget before one is measured.
  double run_cost = 0.01;
  int max_queued = 64;      // runs waiting to start; more → queue full
  int history_rows = 4000;  // rows in a late viewer's hello
};

struct LearnedCost {
  std::string kind;  // cost_kind()
  double cpu_per_sim_second = 0.0;
  long long samples = 0;
};

struct EngineStats {
  int queued = 0;
  int queued_paced = 0, queued_batch = 0;
  int active = 0;             // runs started and not yet ended
  double cpu_budget = 0.0;    // [cores]
  double paced_in_use = 0.0;  // [cores] claimed by the running paced runs
  int paced_running = 0;
  int batch_running = 0;  // batch slots held: pace-0 runs and background chains
  int batch_allowed = 0;  // the workers
  int batch_runs = 0, chains_running = 0, chains_parked = 0;
  double run_cost_prior = 0.0;
  std::vector<LearnedCost> learned;
  int busy_workers = 0;
  int workers = 0;
  double steps_per_second = 0.0;  // control steps, recent average over all runs
  std::uint64_t total_steps = 0;
  int viewers = 0;
  std::uint64_t background_tasks = 0;  // chain steps run (a sweep's flights)
};

enum class SubmitResult { accepted, queue_full, duplicate };

class RunManager {
 public:
  /// `encoder` and `observer` (may be null) must outlive the manager.
  RunManager(const EngineOptions& options, const StreamEncoder& encoder, RunObserver* observer);
  ~RunManager();  // shutdown()
  RunManager(const RunManager&) = delete;
  RunManager& operator=(const RunManager&) = delete;

  /// Whether the start queue has room: any submit would be accepted now.
  bool can_accept() const;
  /// Whether a submit of this config would be accepted now (for a 503 before anything is
  /// stored): it starts, or it may wait in the queue.
  bool can_accept(const config::RunConfig& config) const;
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

  /// Background batch work (a sweep's flights) as a chain of short steps (~2 ms each), run one
  /// after the other on the workers while the chain holds a batch slot (run_scheduler.hpp):
  /// parked at a `yield` when its turn goes to a batch run, resumed when a slot is its again.
  /// `step(stop)` is called with stop = true once if the engine stops first: it must clean up
  /// and return done. False (and `step` dropped, never called) once shutdown() has begun.
  bool run_chain(std::function<ChainStep(bool stop)> step);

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
