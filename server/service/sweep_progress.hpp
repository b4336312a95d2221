#pragma once
/// A sweep's progress as a client sees it, and the part of it read from the store.
///
/// elapsed_s and rate_flights_per_s say how fast the sweep was flown. While it flies they are
/// the runner's: the time since this flying began and the flights it flew per second. Once it is
/// over they come from its stored times: elapsed_s = finished_at − started_at and the rate is
/// the flights recorded over that time. The times span flying only (sweep_repository.hpp,
/// Timing): a sweep resumed after a stop includes the pause; a sweep assembled from files
/// (`octosim sweep merge`, POST /api/sweeps/import) runs from the earliest start to the latest
/// finish of the files that brought its flights (sweep_merge.hpp), so shards flown side by side
/// give the wall time and the rate of the whole, and importing a file again, which adds nothing,
/// changes neither.

#include <cstdint>
#include <optional>

#include "core/run_status.hpp"
#include "sweep/sweep_repository.hpp"

namespace octosim::service {

struct SweepProgressView {
  RunStatus status = RunStatus::queued;
  std::int64_t flights_total = 0, flights_done = 0;
  std::int64_t cases_total = 0, cases_done = 0;
  std::int64_t completed = 0, diverged = 0, grounded = 0, crashed = 0;
  double rate = 0.0;            // flights per second: while running, this flying's; once over, the whole's
  std::optional<double> eta_s;  // while running, once a rate is known
  double elapsed_s = 0.0;       // while running, since this flying began; once over, finished − started
  int queue_position = 0;       // while queued: 1 = next
};

/// The progress of `rec` from the store: its status, flights by outcome, cases complete (counted
/// when `count_cases` and not all there, for a whole sweep only) and, once it is over, its pace.
SweepProgressView stored_progress(sweep::SweepRepository& repo, const sweep::SweepRecord& rec,
                                  bool count_cases);

}  // namespace octosim::service
