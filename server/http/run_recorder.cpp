#include "http/run_recorder.hpp"

#include <nlohmann/json.hpp>

namespace octosim::http {

store::RunStatus to_store_status(engine::LiveStatus s) {
  using engine::LiveStatus;
  switch (s) {
    case LiveStatus::queued:
      return store::RunStatus::queued;
    case LiveStatus::running:
    case LiveStatus::paused:
      return store::RunStatus::running;
    case LiveStatus::completed:
      return store::RunStatus::completed;
    case LiveStatus::diverged:
      return store::RunStatus::diverged;
    case LiveStatus::cancelled:
      return store::RunStatus::cancelled;
    case LiveStatus::failed:
      return store::RunStatus::failed;
    case LiveStatus::interrupted:
      return store::RunStatus::interrupted;
  }
  return store::RunStatus::failed;
}

store::EventRecord to_event_record(const engine::FlightEvent& e) {
  store::EventRecord r;
  r.t = e.t;
  r.kind = e.kind;
  r.detail = nlohmann::json::object({{"detail", e.detail}});
  return r;
}

RunRecorder::RunRecorder(store::StoreWriter& writer, RecorderOptions options)
    : writer_(writer), options_(options) {
  if (options_.rows_per_chunk == 0) options_.rows_per_chunk = 1;
}

RunRecorder::PerRun& RunRecorder::state(const std::string& id) {
  return runs_[id];
}

void RunRecorder::on_started(const std::string& id) {
  writer_.mark_running(id);
}

void RunRecorder::on_rows(const std::string& id, std::vector<double> rows, int n_cols) {
  if (n_cols <= 0 || rows.empty()) return;
  store::TelemetryChunk full;
  {
    std::lock_guard lock(mutex_);
    PerRun& s = state(id);
    if (s.buffer.n_cols != n_cols && !s.buffer.empty()) {
      full = std::move(s.buffer);  // a change of width (should not happen): post what we have
      s.buffer = {};
    }
    s.buffer.n_cols = n_cols;
    if (s.buffer.empty() && rows.size() / static_cast<std::size_t>(n_cols) >= options_.rows_per_chunk &&
        full.empty()) {
      full.data = std::move(rows);
      full.n_cols = n_cols;
    } else {
      s.buffer.data.insert(s.buffer.data.end(), rows.begin(), rows.end());
      if (s.buffer.n_rows() >= options_.rows_per_chunk && full.empty()) {
        full = std::move(s.buffer);
        s.buffer = {};
        s.buffer.n_cols = n_cols;
      }
    }
  }
  if (!full.empty()) writer_.append_telemetry(id, std::move(full));
}

void RunRecorder::on_event(const std::string& id, const engine::FlightEvent& e) {
  writer_.add_event(id, to_event_record(e));
}

void RunRecorder::on_progress(const std::string& id, double progress, double sim_time) {
  const auto now = std::chrono::steady_clock::now();
  {
    std::lock_guard lock(mutex_);
    PerRun& s = state(id);
    if (now - s.last_progress < options_.progress_interval) return;
    s.last_progress = now;
  }
  writer_.update_progress(id, progress, sim_time);
}

void RunRecorder::on_finished(const std::string& id, engine::LiveStatus status, const std::string& reason,
                              const nlohmann::json& metrics, std::vector<double> final_rows, int n_cols,
                              double sim_time) {
  store::RunFinish finish;
  finish.status = to_store_status(status);
  if (finish.status == store::RunStatus::queued || finish.status == store::RunStatus::running)
    finish.status = store::RunStatus::interrupted;
  if (!reason.empty()) finish.reason = reason;
  if (!metrics.is_null() && !(metrics.is_object() && metrics.empty())) finish.metrics = metrics;
  finish.sim_time = sim_time;
  {
    std::lock_guard lock(mutex_);
    auto it = runs_.find(id);
    if (it != runs_.end()) {
      finish.final_chunk = std::move(it->second.buffer);
      runs_.erase(it);
    }
  }
  if (n_cols > 0 && !final_rows.empty()) {
    if (finish.final_chunk.empty() || finish.final_chunk.n_cols == n_cols) {
      finish.final_chunk.n_cols = n_cols;
      finish.final_chunk.data.insert(finish.final_chunk.data.end(), final_rows.begin(), final_rows.end());
    }
  }
  writer_.finish_run(id, std::move(finish));
}

}  // namespace octosim::http
