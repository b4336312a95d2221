#pragma once
/// One live run: its Simulation advanced in chunks on the run's own Asio strand (its chunks
/// never overlap, so its state needs no lock), paced by a timer that holds no thread while
/// waiting, paused, resumed and re-paced by commands applied at the next control step, and
/// cancelled through an atomic flag seen at the next chunk.
///
/// A chunk advances up to ~2 ms of work, then re-posts itself (fair sharing between runs) or,
/// for a paced run, waits until its next control step is due. After each chunk the rows go to
/// the observer (every 0.25 s) and to the run's TelemetryFanout (history, frames at stream_hz).
/// At the end the fan-out and the observer get the RunEnd, then RunContext::on_done(id).

#include <atomic>
#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <chrono>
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

/// What the live runs of one engine share. Outlives them.
struct RunContext {
  RunContext(const StreamEncoder& encoder_, RunObserver* observer_, int history_rows_,
             std::function<void(const std::string& id)> on_done_)
      : encoder(encoder_), observer(observer_), history_rows(history_rows_), on_done(std::move(on_done_)) {}

  const StreamEncoder& encoder;
  RunObserver* const observer;  // may be null
  const int history_rows;
  /// Called on the run's strand once its end went to its viewers and the observer.
  const std::function<void(const std::string& id)> on_done;
  /// Set before any run starts. Called on the run's strand: `cpu_s` of its workers' CPU went to
  /// its chunks (stepping and publishing) for `sim_s` simulated seconds, since the last call.
  std::function<void(const std::string& id, double cpu_s, double sim_s)> on_cost;
  /// Set before any run starts. Called on the run's strand when a pace command took effect.
  std::function<void(const std::string& id, double pace)> on_pace;
  std::atomic<bool> stopping{false};  // the engine is shutting down: chunks stop re-posting
  std::atomic<int> busy{0};           // workers inside a chunk now
  std::atomic<std::uint64_t> total_steps{0};
};

class LiveRun : public std::enable_shared_from_this<LiveRun> {
 public:
  LiveRun(boost::asio::io_context& io, RunContext& context, std::string id, const config::RunConfig& config);

  const std::string& id() const { return id_; }
  TelemetryFanout& fanout() { return fanout_; }
  const TelemetryFanout& fanout() const { return fanout_; }

  /// The run holds a slot: builds its Simulation and starts advancing it (on its strand).
  void start();
  /// Ends the run as cancelled at its next chunk; `never_started`: it was waiting for a slot
  /// (and will not get one), so it ends now without a Simulation.
  void cancel(bool never_started);
  /// Applies the command at the next control step; `reply` gets the ack or the refusal, on the
  /// run's strand.
  void command(Command cmd, std::function<void(const CommandReply&)> reply);
  /// The engine stops: the run ends as interrupted.
  void interrupt();
  /// Its place in the start queue (any thread; see TelemetryFanout::set_queue_position).
  void set_queue_position(std::optional<int> position) { fanout_.set_queue_position(position); }

 private:
  using Clock = std::chrono::steady_clock;
  struct ChunkRows final : TelemetrySink {
    std::vector<double> flat;
    void row(const TelemetryRow& r) override { flat.insert(flat.end(), r.v.begin(), r.v.begin() + r.size); }
  };

  void begin();
  void chunk();
  void schedule(Clock::duration wait);
  void publish(Clock::time_point now);
  void apply(const Command& cmd, const std::function<void(const CommandReply&)>& reply);
  void finish(RunStatus status, const std::string& reason);

  RunContext& context_;
  const std::string id_;
  const config::RunConfig config_;
  const int n_cols_;
  boost::asio::strand<boost::asio::io_context::executor_type> strand_;
  boost::asio::steady_timer timer_;
  std::atomic<bool> cancel_requested_{false};
  TelemetryFanout fanout_;

  // Touched only on the strand.
  std::unique_ptr<Simulation> sim_;
  bool finished_ = false;
  bool paused_ = false;
  bool chunk_posted_ = false;  // a chunk is posted to the strand (not waiting on the timer)
  double pace_;
  Clock::time_point anchor_wall_{};
  double anchor_sim_ = 0.0;
  Clock::time_point last_store_{}, last_progress_{};
  ChunkRows chunk_;
  std::vector<double> store_rows_;
  std::size_t events_seen_ = 0;
  // The timing metrics (sim/metrics.hpp): from the moment the run got its slot to its end (the
  // wall clock, pacing sleeps and pauses included), and inside its chunks only.
  Clock::time_point started_{};
  double compute_seconds_ = 0.0;  // wall time inside chunks
  double cpu_seconds_ = 0.0;      // this run's share of its workers' CPU time
  long long steps_per_chunk_ = 500;
  // What the chunks cost since the last RunContext::on_cost, for the engine's cost model.
  double cost_cpu_ = 0.0, cost_sim_ = 0.0;
  void report_cost(bool final);
};

}  // namespace octosim::engine
