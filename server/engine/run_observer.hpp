#pragma once
/// Persistence hooks of the engine (http::RunRecorder writes them to the store).

#include <string>
#include <vector>

#include "engine/simulation.hpp"
#include "engine/stream_encoder.hpp"

namespace octosim::engine {

/// Called from worker threads, in order per run. Must not block for long (post to a writer
/// thread). Rows are flat row-major, `n_cols` doubles each.
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  virtual void on_started(const std::string& id) = 0;
  virtual void on_rows(const std::string& id, std::vector<double> rows, int n_cols) = 0;
  virtual void on_event(const std::string& id, const FlightEvent& e) = 0;
  virtual void on_progress(const std::string& id, double progress, double sim_time) = 0;
  /// Rows recorded since the last on_rows come with the end, so they commit together. The
  /// metrics carry the timing figures (sim/metrics.hpp) of the run, not of its workers.
  virtual void on_finished(const std::string& id, const RunEnd& end, std::vector<double> final_rows,
                           int n_cols) = 0;
};

}  // namespace octosim::engine
