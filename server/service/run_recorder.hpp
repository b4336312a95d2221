#pragma once
/// The engine's RunObserver that records runs in the store: the rows of each on_rows call are
/// posted to the StoreWriter at once, in chunks of at most rows_per_chunk rows (so a download
/// reads a run a bounded chunk at a time), and the end (the last rows, metrics and status) goes in one
/// finish_run, so a finished run is stored whole or not at all.
///
/// It also knows which runs are finishing: ended in the engine, their finish not yet committed.
/// when_settled() lets a reader wait for that commit instead of polling the store.
/// Called from worker threads (in order per run); it only posts to the writer's queue.

#include <chrono>
#include <cstddef>
#include <functional>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include "engine/run_manager.hpp"
#include "store/records.hpp"
#include "store/store_writer.hpp"

namespace octosim::service {

struct RecorderOptions {
  std::size_t rows_per_chunk = 512;  // ~180 kB a chunk: the writer's queue of 256 jobs stays < 50 MB
  std::chrono::milliseconds progress_interval{250};
};

/// The event as stored: detail {"detail": text}; and back.
store::EventRecord to_event_record(const engine::FlightEvent& e);
engine::FlightEvent to_flight_event(const store::EventRecord& e);

class RunRecorder final : public engine::RunObserver {
 public:
  explicit RunRecorder(store::StoreWriter& writer, RecorderOptions options = {});

  void on_started(const std::string& id) override;
  void on_rows(const std::string& id, std::vector<double> rows, int n_cols) override;
  void on_event(const std::string& id, const engine::FlightEvent& e) override;
  void on_progress(const std::string& id, double progress, double sim_time) override;
  void on_finished(const std::string& id, const engine::RunEnd& end, std::vector<double> final_rows,
                   int n_cols) override;

  /// Calls `then` once the run's finish is committed (from the writer thread), or at once (from
  /// this thread) when the run is not finishing. True when it had to wait.
  bool when_settled(const std::string& id, std::function<void()> then);

 private:
  void post_chunks(const std::string& id, store::TelemetryChunk& rows, bool all);

  store::StoreWriter& writer_;
  RecorderOptions options_;
  std::mutex mutex_;
  std::unordered_map<std::string, std::chrono::steady_clock::time_point> last_progress_;
  std::unordered_map<std::string, std::vector<std::function<void()>>> finishing_;
};

}  // namespace octosim::service
