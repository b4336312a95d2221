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

engine::FlightEvent to_flight_event(const store::EventRecord& e) {
  std::string detail;
  if (auto it = e.detail.find("detail"); e.detail.is_object() && it != e.detail.end() && it->is_string())
    detail = it->get<std::string>();
  return {e.t, e.kind, std::move(detail)};
}

RunRecorder::RunRecorder(store::StoreWriter& writer, RecorderOptions options)
    : writer_(writer), options_(options) {
  if (options_.rows_per_chunk == 0) options_.rows_per_chunk = 1;
}

void RunRecorder::on_started(const std::string& id) {
  writer_.mark_running(id);
}

// Posts the rows in chunks of rows_per_chunk. With `all` every row goes; without, the last
// (1..rows_per_chunk) rows stay in `rows`, for the finish to carry.
void RunRecorder::post_chunks(const std::string& id, store::TelemetryChunk& rows, bool all) {
  const std::size_t per = options_.rows_per_chunk * static_cast<std::size_t>(rows.n_cols);
  std::size_t at = 0;
  while (rows.data.size() - at > per || (all && at < rows.data.size())) {
    const std::size_t n = std::min(per, rows.data.size() - at);
    store::TelemetryChunk c;
    c.n_cols = rows.n_cols;
    c.data.assign(rows.data.begin() + static_cast<std::ptrdiff_t>(at),
                  rows.data.begin() + static_cast<std::ptrdiff_t>(at + n));
    writer_.append_telemetry(id, std::move(c));
    at += n;
  }
  rows.data.erase(rows.data.begin(), rows.data.begin() + static_cast<std::ptrdiff_t>(at));
}

void RunRecorder::on_rows(const std::string& id, std::vector<double> rows, int n_cols) {
  if (n_cols <= 0 || rows.empty()) return;
  // All of it, at once: the engine hands rows over a few times a second, so what is stored lags
  // the flight by that much at most (a crash loses no more). A full writer queue blocks here;
  // rows of one run come from one strand, so their order is kept.
  store::TelemetryChunk chunk{std::move(rows), n_cols};
  post_chunks(id, chunk, true);
}

void RunRecorder::on_event(const std::string& id, const engine::FlightEvent& e) {
  writer_.add_event(id, to_event_record(e));
}

void RunRecorder::on_progress(const std::string& id, double progress, double sim_time) {
  const auto now = std::chrono::steady_clock::now();
  {
    std::lock_guard lock(mutex_);
    auto& last = last_progress_[id];
    if (now - last < options_.progress_interval) return;
    last = now;
  }
  writer_.update_progress(id, progress, sim_time);
}

void RunRecorder::on_finished(const std::string& id, const engine::RunEnd& end,
                              std::vector<double> final_rows, int n_cols) {
  store::RunFinish finish;
  finish.status = is_finished(end.status) ? end.status : RunStatus::interrupted;
  finish.reason = engine::run_error(end.reason);
  if (end.metrics) finish.metrics = engine::metrics_to_json(*end.metrics);
  finish.sim_time = end.sim_time;
  {
    std::lock_guard lock(mutex_);
    last_progress_.erase(id);
    finishing_[id];  // readers wait for the commit from now on
  }
  // Whole chunks go before the finish; the finish carries the last rows, so they commit with it.
  store::TelemetryChunk rest{std::move(final_rows), n_cols};
  if (n_cols > 0) post_chunks(id, rest, false);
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
