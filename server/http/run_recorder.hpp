#pragma once
/// The engine's RunObserver that records runs in the store: rows are buffered per run and
/// posted to the StoreWriter in chunks, progress is throttled, and the end (the last rows,
/// metrics and status) goes in one finish_run, so a finished run is stored whole or not at all.
/// Called from worker threads (in order per run); it only posts to the writer's queue.

#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include "engine/run_manager.hpp"
#include "store/records.hpp"
#include "store/store_writer.hpp"

namespace octosim::http {

struct RecorderOptions {
  std::size_t rows_per_chunk = 512;
  std::chrono::milliseconds progress_interval{250};
};

/// The store's status for an engine's final status (paused and running → running).
store::RunStatus to_store_status(engine::LiveStatus s);
/// The event as stored: detail {"detail": text}.
store::EventRecord to_event_record(const engine::FlightEvent& e);

class RunRecorder final : public engine::RunObserver {
 public:
  explicit RunRecorder(store::StoreWriter& writer, RecorderOptions options = {});

  void on_started(const std::string& id) override;
  void on_rows(const std::string& id, std::vector<double> rows, int n_cols) override;
  void on_event(const std::string& id, const engine::FlightEvent& e) override;
  void on_progress(const std::string& id, double progress, double sim_time) override;
  void on_finished(const std::string& id, engine::LiveStatus status, const std::string& reason,
                   const nlohmann::json& metrics, std::vector<double> final_rows, int n_cols,
                   double sim_time) override;

 private:
  struct PerRun {
    store::TelemetryChunk buffer;
    std::chrono::steady_clock::time_point last_progress{};
  };
  PerRun& state(const std::string& id);  // under mutex_

  store::StoreWriter& writer_;
  RecorderOptions options_;
  std::mutex mutex_;
  std::unordered_map<std::string, PerRun> runs_;
};

}  // namespace octosim::http
