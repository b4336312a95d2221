#pragma once
/// Flying a sweep: one flight (sweep_flight.hpp: fly_flight, FlightInFlight), recording it (record_flight,
/// one transaction), and the whole of a shard on N worker threads (run_sweep), its results streamed into the
/// store as they finish, so memory stays flat in the number of cases.
///
/// A flight flies as `octosim run` flies a config: engine::run_headless, with no pacing and no
/// viewers. It diverging is a result (FlightStatus::diverged); an exception while building or
/// flying it is FlightStatus::crashed with its message, and the sweep goes on.
///
///   SweepPlan plan = *load_sweep(doc).plan;
///   StoreWriter writer(Database::open(path, migrations));
///   std::string id = writer.submit([&](RunRepository& r) {
///     return open_sweep(SweepRepository(r.database()), plan, shard, version, commit).id; }).get();
///   RunSummary s = run_sweep(plan, id, writer, {.workers = 2, .cancel = &stop, .progress = show});

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "engine/chain_step.hpp"
#include "store/records.hpp"
#include "store/store_writer.hpp"
#include "sweep/sweep_flight.hpp"
#include "sweep/sweep_plan.hpp"
#include "sweep/sweep_repository.hpp"

namespace octosim::sweep {

/// Shard `index` of `count` flies the cases k with k % count == index.
struct Shard {
  int index = 0;
  int count = 1;
};
/// How many of n_cases shard `s` flies.
std::int64_t shard_cases(std::int64_t n_cases, const Shard& s);

/// Records flown flights in one transaction: each one's kept run first (if any: rows in chunks
/// of 512, events, finish), then the flights. A flight already recorded is left as it is (and
/// its kept run not stored). Returns how many were new.
std::size_t record_flights(store::RunRepository& runs, const std::string& sweep_id, const SweepPlan& plan,
                           std::vector<FlownFlight> flights);
/// One flight: true when it was new.
bool record_flight(store::RunRepository& runs, const std::string& sweep_id, const SweepPlan& plan,
                   FlownFlight flight);

/// A new sweep row for this plan and shard (queued, no id yet).
SweepRecord new_sweep_record(const SweepPlan& plan, const Shard& shard, const std::string& version,
                             const std::string& git_commit);
/// The sweep row of this plan and shard: found (to resume it) or created (queued).
SweepRecord open_sweep(SweepRepository& repo, const SweepPlan& plan, const Shard& shard,
                       const std::string& version, const std::string& git_commit);

struct SweepProgress {
  std::int64_t flights_total = 0;    // this shard's
  std::int64_t flights_done = 0;     // recorded, those found at the start included
  std::int64_t flights_resumed = 0;  // found recorded at the start (not flown again)
  std::int64_t cases_total = 0;      // this shard's
  std::int64_t cases_done = 0;       // with every controller's flight recorded
  std::int64_t completed = 0, diverged = 0, grounded = 0, crashed = 0, successes = 0;  // flown by this call
  double elapsed_s = 0.0;
  double rate = 0.0;  // flights flown per second by this call
};

/// Hands a chain of steps to a pool (engine::RunManager::run_chain): it calls `step(stop)` until
/// that returns done (with stop = true once if it stops first); false when the pool takes no
/// more (the step is dropped, never called).
using PostChain = std::function<bool(std::function<engine::ChainStep(bool stop)>)>;

struct RunnerOptions {
  /// Flights in the air at once: on this many threads of run_sweep's own, or, with post_chain,
  /// this many chains.
  int workers = 1;
  /// Set: flights fly on that pool instead, as `workers` chains of steps of about chunk_budget
  /// of flying each (a chain yields after each landed flight), so other work queued there (a
  /// server's paced runs) waits for one step at most. The pool must run each chain it accepts
  /// to its end; run_sweep returns once every chain has ended.
  PostChain post_chain;
  std::chrono::microseconds chunk_budget{2000};
  Shard shard;
  /// Read between flights and every engine::kCancelCheckSteps steps within one: once true, the
  /// flights in the air are dropped, the recorded ones committed, and run_sweep returns.
  const std::atomic<bool>* cancel = nullptr;
  /// Called on the thread that called run_sweep, every progress_interval and once at the end.
  std::function<void(const SweepProgress&)> progress;
  std::chrono::milliseconds progress_interval{200};
  std::string version;  // the build, for kept runs
  std::string git_commit;
  /// Kept telemetry waiting for the writer at most [bytes]; workers wait beyond it.
  std::size_t max_pending_bytes = 64u << 20;
  /// Landed flights go to the writer in batches, each committed in one transaction: when a
  /// batch holds batch_flights flights or batch_bytes of kept telemetry, or is batch_interval
  /// old. A process killed loses at most the batches not yet committed; a rerun flies them again.
  std::size_t batch_flights = 64;
  std::size_t batch_bytes = 8u << 20;
  std::chrono::milliseconds batch_interval{250};
};

struct RunSummary {
  SweepProgress progress;
  RunStatus status = RunStatus::completed;  // completed, cancelled, or failed (a write failed)
  std::string error;                        // the first write failure
};

/// Flies every flight of the shard not yet recorded for `sweep_id` (so a rerun resumes), on
/// options.workers threads, posting each result to `writer` as it lands; marks the sweep running,
/// then completed / cancelled / failed once everything posted is committed.
RunSummary run_sweep(const SweepPlan& plan, const std::string& sweep_id, store::StoreWriter& writer,
                     const RunnerOptions& options);

}  // namespace octosim::sweep
