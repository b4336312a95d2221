#pragma once
/// The viewers of one live run and what they are sent: a hello (the run, its columns, the
/// history so far and its events), then frames at `stream_hz`, events, and the end. Every
/// message is encoded once (StreamEncoder) and the same text goes to every viewer.
///
/// The history a late viewer's hello carries is thinned as it grows: rows are kept at a stride
/// that doubles (keeping every other row) whenever more than 2 × history_rows are held, so a
/// run of any length holds at most 2 × history_rows rows, evenly spaced, and a hello shows at
/// most history_rows of them.
///
/// Threads: the publishing side (set_*, publish, frame_if_due, flush_frame, finish) is called
/// by the run's strand only; subscribe, unsubscribe and the readers may be called from any
/// thread. Shared state sits under one mutex, taken once per chunk, never per control step.
/// A viewer that went away (its weak_ptr expired) is dropped at the next broadcast.

#include <array>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "config/run_config.hpp"
#include "core/run_status.hpp"
#include "engine/live_track.hpp"
#include "engine/stream_encoder.hpp"

namespace octosim::engine {

/// What a live run shows of itself (GET /api/runs/{id} while it is live).
struct RunSnapshot {
  std::string id;
  RunStatus status = RunStatus::queued;
  bool paused = false;
  double sim_time = 0.0;
  double progress = 0.0;              // 0..1
  double pace = 0.0;                  // in force now (a pace command changes it)
  std::optional<int> queue_position;  // 1-based place in the start queue, while queued
  std::vector<FlightEvent> events;
};

class TelemetryFanout {
 public:
  using Clock = std::chrono::steady_clock;

  /// `columns` name the rows' columns (their count is the row width).
  TelemetryFanout(const StreamEncoder& encoder, std::string id, const config::RunConfig& config,
                  std::vector<std::string> columns, int history_rows);

  // --- the run's strand
  void set_status(RunStatus status);
  void set_paused(bool paused);
  void set_pace(double pace);
  /// A chunk's recorded rows (flat, row-major) and new events, with the run's time and
  /// progress after it: rows join the history and, spaced (pace or 1) / stream_hz of simulated
  /// time apart, the next frame; events are recorded and sent to every viewer now.
  void publish(std::span<const double> rows, std::span<const FlightEvent> events, double sim_time,
               double progress);
  /// Sends the pending frame rows if 1 / stream_hz has passed since the last frame.
  void frame_if_due(Clock::time_point now);
  /// Sends the pending frame rows now (before the end).
  void flush_frame(Clock::time_point now);
  /// Records the end, sends it to every viewer and lets them go; later subscribers get hello
  /// and end at once.
  void finish(const RunEnd& end);
  /// The axes some viewer wants the internals of (bit idx(axis)), when an internals message is
  /// due (at most kInternalsHz of wall-clock time): 0 when none is. One relaxed load when no
  /// viewer asks.
  unsigned internals_due(Clock::time_point now) const;
  /// Sends these internals to the viewers that asked for their axis (and counts the time).
  void publish_internals(std::span<const InternalsSnapshot> snapshots, Clock::time_point now);
  static constexpr double kInternalsHz = 10.0;

  // --- any thread
  /// The run's place in the start queue changed (nullopt: it left the queue): the snapshot says
  /// so and, while the run is queued, every viewer gets a frame without rows carrying it.
  void set_queue_position(std::optional<int> position);
  /// Sends the viewer its hello, then (if the run is over) the end; else it receives what the
  /// run publishes from now on. No frame or event can reach it before its hello.
  void subscribe(std::shared_ptr<StreamSubscriber> viewer);
  void unsubscribe(const StreamSubscriber* viewer);
  /// The viewer's wish for one axis's internals (nullopt: none). It must be subscribed.
  void set_internals(const StreamSubscriber* viewer, std::optional<control::Axis> axis);
  /// The axes viewers want now (bit idx(axis)).
  unsigned internals_axes() const { return internals_axes_.load(std::memory_order_relaxed); }
  RunSnapshot snapshot() const;
  /// The run's state, its latest position and reference, and its x-y trace over the last
  /// `window` simulated seconds in at most `max_points` points (the class view).
  LiveTrack track(double window, std::size_t max_points) const;
  bool finished() const;
  int viewer_count() const;
  /// Rows held for the hello (at most 2 × history_rows).
  std::size_t history_size() const;

 private:
  std::vector<std::shared_ptr<StreamSubscriber>> targets_locked();
  void send_frame(Clock::time_point now);

  const StreamEncoder& encoder_;
  const std::string id_;
  const config::RunConfig config_;
  const std::vector<std::string> columns_;
  const int n_cols_;
  const std::size_t history_rows_;
  const TrackColumns track_cols_;

  // The strand's.
  std::vector<double> frame_rows_;
  double next_frame_row_t_ = -1.0;
  double frame_spacing_;  // simulated time between two rows of a frame
  Clock::time_point last_frame_{};
  Clock::time_point last_internals_{};
  double sim_time_ = 0.0, progress_ = 0.0;

  // Under mu_.
  mutable std::mutex mu_;
  RunSnapshot state_;
  std::vector<std::weak_ptr<StreamSubscriber>> viewers_;
  std::vector<double> history_;  // flat, every history_stride_-th row recorded
  long long history_stride_ = 1, history_seen_ = 0;
  std::optional<StreamMessage> end_;
  // The newest row's position and reference: the history may have skipped it (its stride).
  std::optional<TrackPoint> latest_;
  double latest_z_ = 0.0, latest_z_d_ = 0.0;
  struct InternalsWish {
    const StreamSubscriber* viewer;
    control::Axis axis;
  };
  std::vector<InternalsWish> internals_wishes_;
  void update_internals_axes_locked();

  std::atomic<unsigned> internals_axes_{0};
};

}  // namespace octosim::engine
