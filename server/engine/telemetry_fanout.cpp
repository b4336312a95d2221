#include "engine/telemetry_fanout.hpp"

#include <algorithm>

namespace octosim::engine {

namespace {
double stream_hz(const config::RunConfig& c) {
  return std::max(c.stream_hz, 1e-3);
}
}  // namespace

TelemetryFanout::TelemetryFanout(const StreamEncoder& encoder, std::string id,
                                 const config::RunConfig& config, std::vector<std::string> columns,
                                 int history_rows)
    : encoder_(encoder),
      id_(std::move(id)),
      config_(config),
      columns_(std::move(columns)),
      n_cols_(static_cast<int>(columns_.size())),
      history_rows_(static_cast<std::size_t>(std::max(1, history_rows))),
      track_cols_(TrackColumns::of(columns_)),
      frame_spacing_((config.pace > 0 ? config.pace : 1.0) / stream_hz(config)) {
  state_.id = id_;
  state_.pace = config.pace;
}

void TelemetryFanout::set_status(RunStatus status) {
  std::lock_guard lock(mu_);
  state_.status = status;
  if (status != RunStatus::queued) state_.queue_position.reset();
}

void TelemetryFanout::set_queue_position(std::optional<int> position) {
  std::lock_guard lock(mu_);
  if (state_.queue_position == position) return;
  state_.queue_position = position;
  if (end_ || state_.status != RunStatus::queued) return;
  // Under the lock, as a hello is sent: the order a viewer sees is the order of the changes.
  const StreamMessage msg{MessageKind::frame, encoder_.frame({0.0, 0.0, RowsView{{}, n_cols_}, position})};
  for (const auto& v : targets_locked()) v->deliver(msg);
}

void TelemetryFanout::set_paused(bool paused) {
  std::lock_guard lock(mu_);
  state_.paused = paused;
}

void TelemetryFanout::set_pace(double pace) {
  frame_spacing_ = (pace > 0 ? pace : 1.0) / stream_hz(config_);
  std::lock_guard lock(mu_);
  state_.pace = pace;
}

void TelemetryFanout::publish(std::span<const double> rows, std::span<const FlightEvent> events,
                              double sim_time, double progress) {
  const std::size_t nc = static_cast<std::size_t>(n_cols_);
  const std::size_t n = nc > 0 ? rows.size() / nc : 0;
  for (std::size_t r = 0; r < n; ++r) {
    const double t = rows[r * nc];
    if (t >= next_frame_row_t_) {
      frame_rows_.insert(frame_rows_.end(), rows.begin() + r * nc, rows.begin() + (r + 1) * nc);
      next_frame_row_t_ = t + frame_spacing_ * 0.999;
    }
  }
  sim_time_ = sim_time;
  progress_ = progress;
  std::vector<std::shared_ptr<StreamSubscriber>> targets;
  {
    std::lock_guard lock(mu_);
    for (std::size_t r = 0; r < n; ++r) {
      if (history_seen_++ % history_stride_ != 0) continue;
      history_.insert(history_.end(), rows.begin() + r * nc, rows.begin() + (r + 1) * nc);
      if (history_.size() / nc > 2 * history_rows_) {
        // Keep every other row and double the stride: bounded, and still evenly spaced.
        const std::size_t held = history_.size() / nc;
        for (std::size_t k = 1; 2 * k < held; ++k)
          std::copy_n(history_.begin() + 2 * k * nc, nc, history_.begin() + k * nc);
        history_.resize(((held + 1) / 2) * nc);
        history_stride_ *= 2;
      }
    }
    if (n > 0 && track_cols_.complete()) {
      const double* last = rows.data() + (n - 1) * nc;
      const TrackColumns& c = track_cols_;
      latest_ = TrackPoint{last[c.t], last[c.x], last[c.y], last[c.x_d], last[c.y_d]};
      latest_z_ = last[c.z];
      latest_z_d_ = last[c.z_d];
    }
    state_.sim_time = sim_time;
    state_.progress = progress;
    state_.events.insert(state_.events.end(), events.begin(), events.end());
    if (!events.empty()) targets = targets_locked();
  }
  for (const FlightEvent& e : events) {
    const StreamMessage msg{MessageKind::event, encoder_.event(e)};
    for (const auto& v : targets) v->deliver(msg);
  }
}

void TelemetryFanout::frame_if_due(Clock::time_point now) {
  if (std::chrono::duration<double>(now - last_frame_).count() >= 1.0 / stream_hz(config_)) send_frame(now);
}

void TelemetryFanout::flush_frame(Clock::time_point now) {
  send_frame(now);
}

void TelemetryFanout::send_frame(Clock::time_point now) {
  last_frame_ = now;
  if (frame_rows_.empty()) return;
  const StreamMessage msg{MessageKind::frame,
                          encoder_.frame({sim_time_, progress_, RowsView{frame_rows_, n_cols_}})};
  frame_rows_.clear();
  std::vector<std::shared_ptr<StreamSubscriber>> targets;
  {
    std::lock_guard lock(mu_);
    targets = targets_locked();
  }
  for (const auto& v : targets) v->deliver(msg);
}

void TelemetryFanout::finish(const RunEnd& end) {
  const StreamMessage msg{MessageKind::end, encoder_.end(end)};
  std::vector<std::shared_ptr<StreamSubscriber>> targets;
  {
    std::lock_guard lock(mu_);
    if (end_) return;
    state_.status = end.status;
    state_.paused = false;
    state_.sim_time = end.sim_time;
    if (end.status == RunStatus::completed) state_.progress = 1.0;
    end_ = msg;
    targets = targets_locked();
    viewers_.clear();
    internals_wishes_.clear();
    update_internals_axes_locked();
  }
  for (const auto& v : targets) v->deliver(msg);
}

unsigned TelemetryFanout::internals_due(Clock::time_point now) const {
  const unsigned axes = internals_axes_.load(std::memory_order_relaxed);
  if (axes == 0) return 0;
  return std::chrono::duration<double>(now - last_internals_).count() >= 1.0 / kInternalsHz ? axes : 0;
}

void TelemetryFanout::publish_internals(std::span<const InternalsSnapshot> snapshots, Clock::time_point now) {
  last_internals_ = now;
  if (snapshots.empty()) return;
  std::array<std::optional<StreamMessage>, control::kAxes> by_axis;
  for (const InternalsSnapshot& s : snapshots)
    by_axis[control::idx(s.in.axis)] = StreamMessage{MessageKind::internals, encoder_.internals(s)};
  std::vector<std::pair<std::shared_ptr<StreamSubscriber>, StreamMessage>> targets;
  {
    std::lock_guard lock(mu_);
    const std::vector<std::shared_ptr<StreamSubscriber>> live = targets_locked();
    // A viewer that went away without unsubscribing wants nothing any more.
    std::erase_if(internals_wishes_, [&](const InternalsWish& w) {
      return std::none_of(live.begin(), live.end(), [&](const auto& v) { return v.get() == w.viewer; });
    });
    update_internals_axes_locked();
    for (const std::shared_ptr<StreamSubscriber>& v : live)
      for (const InternalsWish& w : internals_wishes_)
        if (w.viewer == v.get() && by_axis[control::idx(w.axis)])
          targets.emplace_back(v, *by_axis[control::idx(w.axis)]);
  }
  for (auto& [v, msg] : targets) v->deliver(std::move(msg));
}

void TelemetryFanout::set_internals(const StreamSubscriber* viewer, std::optional<control::Axis> axis) {
  std::lock_guard lock(mu_);
  std::erase_if(internals_wishes_, [viewer](const InternalsWish& w) { return w.viewer == viewer; });
  if (axis && !end_) internals_wishes_.push_back({viewer, *axis});
  update_internals_axes_locked();
}

void TelemetryFanout::update_internals_axes_locked() {
  unsigned axes = 0;
  for (const InternalsWish& w : internals_wishes_) axes |= 1u << control::idx(w.axis);
  internals_axes_.store(axes, std::memory_order_relaxed);
}

std::vector<std::shared_ptr<StreamSubscriber>> TelemetryFanout::targets_locked() {
  std::vector<std::shared_ptr<StreamSubscriber>> targets;
  targets.reserve(viewers_.size());
  std::erase_if(viewers_, [&](const std::weak_ptr<StreamSubscriber>& w) {
    auto v = w.lock();
    if (!v) return true;
    targets.push_back(std::move(v));
    return false;
  });
  return targets;
}

void TelemetryFanout::subscribe(std::shared_ptr<StreamSubscriber> viewer) {
  std::lock_guard lock(mu_);
  const std::size_t held = n_cols_ > 0 ? history_.size() / static_cast<std::size_t>(n_cols_) : 0;
  const std::size_t every = std::max<std::size_t>(1, (held + history_rows_ - 1) / history_rows_);
  const HelloData hello{id_,
                        config_,
                        state_.status,
                        state_.paused,
                        state_.progress,
                        state_.sim_time,
                        columns_,
                        RowsView{history_, n_cols_, every},
                        state_.events,
                        state_.queue_position};
  // Delivered under the lock (deliver() only queues): no frame or event can overtake the hello,
  // since every broadcast reads the viewer list under the same lock.
  viewer->deliver({MessageKind::hello, encoder_.hello(hello)});
  if (end_)
    viewer->deliver(*end_);
  else
    viewers_.push_back(std::move(viewer));
}

void TelemetryFanout::unsubscribe(const StreamSubscriber* viewer) {
  std::lock_guard lock(mu_);
  std::erase_if(viewers_, [viewer](const std::weak_ptr<StreamSubscriber>& w) {
    auto s = w.lock();
    return !s || s.get() == viewer;
  });
  std::erase_if(internals_wishes_, [viewer](const InternalsWish& w) { return w.viewer == viewer; });
  update_internals_axes_locked();
}

RunSnapshot TelemetryFanout::snapshot() const {
  std::lock_guard lock(mu_);
  return state_;
}

LiveTrack TelemetryFanout::track(double window, std::size_t max_points) const {
  LiveTrack k;
  std::lock_guard lock(mu_);
  k.id = id_;
  k.status = state_.status;
  k.paused = state_.paused;
  k.sim_time = state_.sim_time;
  k.progress = state_.progress;
  k.pace = state_.pace;
  if (max_points == 0) return k;
  k.trace.reserve(max_points + 1);
  // The window ends at the newest row, which the history may have skipped.
  const double from = (latest_ ? latest_->t : state_.sim_time) - window;
  thin_track(history_, n_cols_, track_cols_, from, latest_ ? max_points - 1 : max_points, k.trace);
  if (latest_) {
    k.latest = latest_;
    k.z = latest_z_;
    k.z_d = latest_z_d_;
    if (k.trace.empty() || k.trace.back().t < latest_->t) k.trace.push_back(*latest_);
  }
  return k;
}

bool TelemetryFanout::finished() const {
  std::lock_guard lock(mu_);
  return end_.has_value();
}

int TelemetryFanout::viewer_count() const {
  std::lock_guard lock(mu_);
  return static_cast<int>(viewers_.size());
}

std::size_t TelemetryFanout::history_size() const {
  std::lock_guard lock(mu_);
  return n_cols_ > 0 ? history_.size() / static_cast<std::size_t>(n_cols_) : 0;
}

}  // namespace octosim::engine
