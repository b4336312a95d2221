#include "service/run_recorder.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "engine/run_report.hpp"

namespace octosim::service {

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

void RunRecorder::on_started(const std::string& id) {
  writer_.mark_running(id);
}

// Posts the buffer's rows in chunks of rows_per_chunk; with `all`, the remainder too.
void RunRecorder::post_full_chunks(const std::string& id, store::TelemetryChunk& buffer, bool all) {
  const auto cols = static_cast<std::size_t>(buffer.n_cols);
  const std::size_t per = options_.rows_per_chunk * cols;
  std::size_t at = 0;
  while (buffer.data.size() - at >= per || (all && at < buffer.data.size())) {
    const std::size_t n = std::min(per, buffer.data.size() - at);
    store::TelemetryChunk c;
    c.n_cols = buffer.n_cols;
    c.data.assign(buffer.data.begin() + static_cast<std::ptrdiff_t>(at),
                  buffer.data.begin() + static_cast<std::ptrdiff_t>(at + n));
    writer_.append_telemetry(id, std::move(c));
    at += n;
  }
  buffer.data.erase(buffer.data.begin(), buffer.data.begin() + static_cast<std::ptrdiff_t>(at));
}

void RunRecorder::on_rows(const std::string& id, std::vector<double> rows, int n_cols) {
  if (n_cols <= 0 || rows.empty()) return;
  store::TelemetryChunk ready;
  {
    std::lock_guard lock(mutex_);
    PerRun& s = runs_[id];
    if (s.buffer.n_cols != n_cols && !s.buffer.empty()) {
      ready = std::move(s.buffer);  // a change of width (should not happen): post what we have
      s.buffer = {};
    }
    s.buffer.n_cols = n_cols;
    s.buffer.data.insert(s.buffer.data.end(), rows.begin(), rows.end());
    ready.data.insert(ready.data.end(), s.buffer.data.begin(), s.buffer.data.end());
    ready.n_cols = n_cols;
    s.buffer.data.clear();
  }
  // Posted outside the lock (a full writer queue blocks here), all of it: the engine hands rows
  // over a few times a second, so what is stored lags the flight by that much at most (a
  // crash loses no more). Rows of one run come from one strand, so order is kept.
  if (!ready.empty()) post_full_chunks(id, ready, true);
}

void RunRecorder::on_event(const std::string& id, const engine::FlightEvent& e) {
  writer_.add_event(id, to_event_record(e));
}

void RunRecorder::on_progress(const std::string& id, double progress, double sim_time) {
  const auto now = std::chrono::steady_clock::now();
  {
    std::lock_guard lock(mutex_);
    PerRun& s = runs_[id];
    if (now - s.last_progress < options_.progress_interval) return;
    s.last_progress = now;
  }
  writer_.update_progress(id, progress, sim_time);
}

void RunRecorder::on_finished(const std::string& id, const engine::RunEnd& end,
                              std::vector<double> final_rows, int n_cols) {
  store::RunFinish finish;
  finish.status = is_finished(end.status) ? end.status : RunStatus::interrupted;
  if (!end.reason.empty()) finish.reason = end.reason;
  if (end.metrics) finish.metrics = engine::metrics_to_json(*end.metrics);
  finish.sim_time = end.sim_time;
  store::TelemetryChunk rest;
  {
    std::lock_guard lock(mutex_);
    if (auto it = runs_.find(id); it != runs_.end()) {
      rest = std::move(it->second.buffer);
      runs_.erase(it);
    }
    finishing_[id];  // readers wait for the commit from now on
  }
  if (n_cols > 0 && !final_rows.empty() && (rest.empty() || rest.n_cols == n_cols)) {
    rest.n_cols = n_cols;
    rest.data.insert(rest.data.end(), final_rows.begin(), final_rows.end());
  }
  // All but the last chunk's worth go before the finish; the finish carries the rest.
  if (rest.n_rows() > options_.rows_per_chunk) {
    const std::size_t keep = rest.n_rows() % options_.rows_per_chunk;
    store::TelemetryChunk head;
    head.n_cols = rest.n_cols;
    const auto split =
        rest.data.end() - static_cast<std::ptrdiff_t>(keep * static_cast<std::size_t>(rest.n_cols));
    head.data.assign(rest.data.begin(), split);
    rest.data.erase(rest.data.begin(), split);
    post_full_chunks(id, head, true);
  }
  finish.final_chunk = std::move(rest);
  auto settle = [this, id](std::exception_ptr) {
    std::vector<std::function<void()>> waiters;
    {
      std::lock_guard lock(mutex_);
      if (auto it = finishing_.find(id); it != finishing_.end()) {
        waiters = std::move(it->second);
        finishing_.erase(it);
      }
    }
    for (auto& w : waiters) w();
  };
  if (!writer_.finish_run(id, std::move(finish), settle)) settle(nullptr);  // writer closed
}

bool RunRecorder::when_settled(const std::string& id, std::function<void()> then) {
  {
    std::lock_guard lock(mutex_);
    if (auto it = finishing_.find(id); it != finishing_.end()) {
      it->second.push_back(std::move(then));
      return true;
    }
  }
  then();
  return false;
}

}  // namespace octosim::service
