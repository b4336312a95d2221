#pragma once
/// What the class view shows of one live run (GET /api/class): its state, where it is against
/// its reference at the latest recorded row, and a short x-y trace of the last seconds, thinned
/// to a few points. Built from the run's telemetry fan-out under its lock at the cost of the
/// points taken (a binary search and a strided copy), never a copy of the history.

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/run_status.hpp"

namespace octosim::engine {

/// Where the position and reference columns sit in a row.
struct TrackColumns {
  int t = 0, x = -1, y = -1, z = -1, x_d = -1, y_d = -1, z_d = -1;
  bool complete() const { return x >= 0 && y >= 0 && z >= 0 && x_d >= 0 && y_d >= 0 && z_d >= 0; }
  static TrackColumns of(const std::vector<std::string>& columns);
};

struct TrackPoint {
  double t = 0.0, x = 0.0, y = 0.0, x_d = 0.0, y_d = 0.0;
};

struct LiveTrack {
  std::string id;
  RunStatus status = RunStatus::queued;
  bool paused = false;
  double sim_time = 0.0, progress = 0.0, pace = 0.0;
  /// The latest recorded row's position and reference [m] (none before the first row).
  std::optional<TrackPoint> latest;
  double z = 0.0, z_d = 0.0;
  std::vector<TrackPoint> trace;  // oldest first, the latest row last
};

/// The rows of `rows` (flat, row-major, `n_cols` wide, t ascending) with t ≥ `from`, at most
/// `max_points` of them evenly spaced, always with the last row; appended to `out`.
void thin_track(std::span<const double> rows, int n_cols, const TrackColumns& cols, double from,
                std::size_t max_points, std::vector<TrackPoint>& out);

}  // namespace octosim::engine
