#include "service/sweep_progress.hpp"

namespace octosim::service {

SweepProgressView stored_progress(sweep::SweepRepository& repo, const sweep::SweepRecord& rec,
                                  bool count_cases) {
  SweepProgressView v;
  v.status = rec.status;
  v.flights_total = rec.shard_flights;
  v.flights_done = rec.flights_recorded;
  v.cases_total = rec.n_cases;
  const int n_ctrl = rec.n_cases > 0 ? static_cast<int>(rec.n_flights / rec.n_cases) : 1;
  if (rec.flights_recorded >= rec.shard_flights)
    v.cases_done = rec.n_cases;  // all there: no need to count
  else if (count_cases && rec.shard_count == 1)
    v.cases_done =
        rec.n_cases - static_cast<std::int64_t>(repo.incomplete_cases(rec.id, rec.n_cases, n_ctrl).size());
  const sweep::FlightCounts counts = repo.count_outcomes(rec.id);
  v.completed = counts.completed;
  v.diverged = counts.diverged;
  v.grounded = counts.grounded;
  v.crashed = counts.crashed;
  if (rec.started_at && rec.finished_at && *rec.finished_at > *rec.started_at) {
    v.elapsed_s = *rec.finished_at - *rec.started_at;
    v.rate = static_cast<double>(v.flights_done) / v.elapsed_s;
  }
  return v;
}

}  // namespace octosim::service
