#include "engine/live_track.hpp"

#include <algorithm>

namespace octosim::engine {

TrackColumns TrackColumns::of(const std::vector<std::string>& columns) {
  TrackColumns c;
  const auto at = [&](const char* name) {
    auto it = std::find(columns.begin(), columns.end(), name);
    return it == columns.end() ? -1 : static_cast<int>(it - columns.begin());
  };
  c.t = 0;
  c.x = at("x");
  c.y = at("y");
  c.z = at("z");
  c.x_d = at("x_d");
  c.y_d = at("y_d");
  c.z_d = at("z_d");
  return c;
}

void thin_track(std::span<const double> rows, int n_cols, const TrackColumns& cols, double from,
                std::size_t max_points, std::vector<TrackPoint>& out) {
  if (n_cols <= 0 || !cols.complete() || max_points == 0) return;
  const std::size_t nc = static_cast<std::size_t>(n_cols);
  const std::size_t n = rows.size() / nc;
  if (n == 0) return;
  const auto t_of = [&](std::size_t r) { return rows[r * nc + static_cast<std::size_t>(cols.t)]; };
  // The first row at or after `from` (rows are in time order).
  std::size_t lo = 0, hi = n - 1;
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (t_of(mid) < from)
      lo = mid + 1;
    else
      hi = mid;
  }
  const std::size_t span = n - lo;
  const std::size_t stride = (span + max_points - 1) / max_points;
  // Counted back from the last row, so the newest position is always in the trace.
  std::size_t first = n - 1 - ((span - 1) / stride) * stride;
  for (std::size_t r = first; r < n; r += stride) {
    const double* row = rows.data() + r * nc;
    out.push_back({row[cols.t], row[cols.x], row[cols.y], row[cols.x_d], row[cols.y_d]});
  }
}

}  // namespace octosim::engine
