#pragma once
/// The stream of a live run as the engine sees it: typed messages (hello, frame, event, reply,
/// end), the StreamEncoder that turns each into the text sent on the wire, and the viewers it
/// goes to. The engine writes no wire format: `http::JsonStreamEncoder` (http/stream_json.hpp)
/// writes the WebSocket JSON the README describes.

#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "config/run_config.hpp"
#include "core/run_status.hpp"
#include "engine/internals.hpp"
#include "engine/simulation.hpp"
#include "sim/metrics.hpp"

namespace octosim::engine {

/// What a stream message is, so that a viewer's queue can tell what it may drop.
enum class MessageKind { hello, frame, event, ack, error, end, internals };

/// One text message of the stream, serialized once and shared by all viewers.
struct StreamMessage {
  MessageKind kind;
  std::shared_ptr<const std::string> text;
  /// Only frames and internals may be dropped by a slow viewer; hello, events, acks and end
  /// may not.
  bool droppable() const { return kind == MessageKind::frame || kind == MessageKind::internals; }
};

/// A viewer of one run (a WebSocket session). deliver() is called from worker threads; it must
/// return at once (queue, and drop the oldest droppable message if full).
class StreamSubscriber {
 public:
  virtual ~StreamSubscriber() = default;
  virtual void deliver(StreamMessage message) = 0;
};

/// Telemetry rows, flat row-major with `n_cols` doubles each; only every `every`-th row counts
/// (row 0, every, 2 × every, ...), so a thinned view needs no copy.
struct RowsView {
  std::span<const double> flat;
  int n_cols = 0;
  std::size_t every = 1;

  std::size_t size() const {
    if (n_cols <= 0 || every == 0) return 0;
    const std::size_t all = flat.size() / static_cast<std::size_t>(n_cols);
    return (all + every - 1) / every;
  }
  std::span<const double> row(std::size_t i) const {
    return flat.subspan(i * every * static_cast<std::size_t>(n_cols), static_cast<std::size_t>(n_cols));
  }
};

/// A viewer's first message: the run (its config, id, status), the columns, the history so far
/// (thinned) and the events so far.
struct HelloData {
  const std::string& id;
  const config::RunConfig& config;
  RunStatus status;
  bool paused;
  double progress;  // 0..1
  double t;         // simulated time [s]
  const std::vector<std::string>& columns;
  RowsView history;
  std::span<const FlightEvent> events;
  std::optional<int> queue_position{};  // 1-based place in the start queue, while it waits
};

/// Rows recorded since the last frame, with the run's time and progress.
struct FrameData {
  double t;
  double progress;
  RowsView rows;
  /// While the run waits to start: its place in the queue (a frame without rows tells the
  /// viewers each time it changes); nullopt once it runs.
  std::optional<int> queue_position{};
};

/// The answer to a live command: acknowledged (`ok`, with the command's name and the simulation
/// time it took effect at) or refused (`detail` says why).
struct CommandReply {
  std::string id{};  // the client's
  bool ok = false;
  std::string command{};
  double t = 0.0;
  std::string detail{};
};

/// How a run ended. `metrics` is empty when the run never started a simulation (cancelled while
/// queued, refused by the Simulation, interrupted before it started).
struct RunEnd {
  RunStatus status = RunStatus::completed;
  std::string reason{};  // why it did not complete ("" when it did)
  std::optional<sim::Metrics> metrics{};
  double sim_time = 0.0;
};

/// Serializes stream messages. Called from many worker threads at once: an implementation must
/// be stateless (or thread-safe). Each message is encoded once and shared by every viewer.
class StreamEncoder {
 public:
  using Text = std::shared_ptr<const std::string>;
  virtual ~StreamEncoder() = default;
  virtual Text hello(const HelloData& hello) const = 0;
  virtual Text frame(const FrameData& frame) const = 0;
  virtual Text event(const FlightEvent& event) const = 0;
  virtual Text reply(const CommandReply& reply) const = 0;
  virtual Text end(const RunEnd& end) const = 0;
  /// A subsystem's insides at one control step, for the viewers that asked for its axis.
  virtual Text internals(const InternalsSnapshot& snapshot) const = 0;
};

}  // namespace octosim::engine
