#include "sweep/sweep_runner.hpp"

#include <algorithm>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <unordered_map>

#include "engine/run_report.hpp"

namespace octosim::sweep {

using nlohmann::json;

namespace {

constexpr std::size_t kRowsPerChunk = 512;  // as service::RunRecorder stores a run

}  // namespace

std::int64_t shard_cases(std::int64_t n_cases, const Shard& s) {
  if (s.count <= 0 || s.index < 0 || s.index >= s.count || n_cases <= s.index) return 0;
  return (n_cases - s.index + s.count - 1) / s.count;
}

std::size_t record_flights(store::RunRepository& runs, const std::string& sweep_id, const SweepPlan& plan,
                           std::vector<FlownFlight> flights) {
  store::Database& db = runs.database();
  store::Transaction tx(db);
  std::vector<const FlightRecord*> records;
  for (FlownFlight& flight : flights) {
    if (flight.kept) {
      {
        store::Statement s = db.prepare(
            "SELECT 1 FROM sweep_flights WHERE sweep_id = ?1 AND case_index = ?2 AND controller_index = ?3");
        s.bind(1, sweep_id).bind(2, flight.record.case_index).bind(3, flight.record.controller_index);
        if (s.step()) continue;  // recorded already, with its own run
      }
      KeptRun& k = *flight.kept;
      const std::string id = runs.create_run(k.run);
      const std::size_t n_cols = static_cast<std::size_t>(std::max(1, k.rows.n_cols));
      const std::size_t n_rows = k.rows.n_rows();
      std::size_t at = 0;
      while (n_rows - at > kRowsPerChunk) {  // whole chunks first; the finish carries the last
        store::TelemetryChunk c;
        c.n_cols = k.rows.n_cols;
        c.data.assign(k.rows.data.begin() + static_cast<std::ptrdiff_t>(at * n_cols),
                      k.rows.data.begin() + static_cast<std::ptrdiff_t>((at + kRowsPerChunk) * n_cols));
        runs.append_telemetry(id, c);
        at += kRowsPerChunk;
      }
      for (const auto& e : k.events) runs.add_event(id, e);
      k.finish.final_chunk.n_cols = k.rows.n_cols;
      k.finish.final_chunk.data.assign(k.rows.data.begin() + static_cast<std::ptrdiff_t>(at * n_cols),
                                       k.rows.data.end());
      if (k.finish.final_chunk.data.empty()) k.finish.final_chunk.n_cols = 0;
      runs.finish_run(id, k.finish);
      flight.record.run_id = id;
      k.rows = {};
    }
    records.push_back(&flight.record);
  }
  const std::size_t added = SweepRepository(db).insert_flights(sweep_id, records, plan.spec().metrics);
  tx.commit();
  return added;
}

bool record_flight(store::RunRepository& runs, const std::string& sweep_id, const SweepPlan& plan,
                   FlownFlight flight) {
  std::vector<FlownFlight> one;
  one.push_back(std::move(flight));
  return record_flights(runs, sweep_id, plan, std::move(one)) == 1;
}

SweepRecord open_sweep(SweepRepository& repo, const SweepPlan& plan, const Shard& shard,
                       const std::string& version, const std::string& git_commit) {
  if (auto found = repo.find_sweep(plan.hash(), shard.index, shard.count)) return *found;
  SweepRecord s = new_sweep_record(plan, shard, version, git_commit);
  s.id = repo.create_sweep(s);
  return *repo.get_sweep(s.id);
}

SweepRecord new_sweep_record(const SweepPlan& plan, const Shard& shard, const std::string& version,
                             const std::string& git_commit) {
  SweepRecord s;
  s.name = plan.spec().name;
  s.spec = to_json(plan.spec());
  s.spec_hash = plan.hash();
  s.shard_index = shard.index;
  s.shard_count = shard.count;
  s.n_cases = plan.n_cases();
  s.n_flights = plan.n_flights();
  s.shard_flights = shard_cases(plan.n_cases(), shard) * plan.n_controllers();
  s.version = version;
  s.git_commit = git_commit;
  return s;
}

RunSummary run_sweep(const SweepPlan& plan, const std::string& sweep_id, store::StoreWriter& writer,
                     const RunnerOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const Shard shard = options.shard;
  const int n_ctrl = plan.n_controllers();
  const std::int64_t n_shard_cases = shard_cases(plan.n_cases(), shard);
  const std::int64_t total = n_shard_cases * n_ctrl;

  // What is already recorded (a rerun resumes), this shard's flights only. With nothing left to
  // fly the sweep does not run again: its times stay those of the flights it has.
  std::vector<std::int64_t> recorded =
      writer
          .submit([&](store::RunRepository& r) {
            SweepRepository repo(r.database());
            std::vector<std::int64_t> ids = repo.recorded_flights(sweep_id, n_ctrl);
            std::erase_if(ids, [&](std::int64_t id) { return (id / n_ctrl) % shard.count != shard.index; });
            if (static_cast<std::int64_t>(ids.size()) < total) repo.set_status(sweep_id, RunStatus::running);
            return ids;
          })
          .get();
  const bool nothing_left = static_cast<std::int64_t>(recorded.size()) >= total;

  std::mutex mutex;
  std::condition_variable changed;
  SweepProgress progress;
  progress.flights_total = total;
  progress.cases_total = n_shard_cases;
  progress.flights_resumed = progress.flights_done = static_cast<std::int64_t>(recorded.size());
  std::unordered_map<std::int64_t, int> partial;  // case -> flights recorded, until all are
  for (std::int64_t id : recorded)
    if (++partial[id / n_ctrl] == n_ctrl) {
      partial.erase(id / n_ctrl);
      ++progress.cases_done;
    }
  std::size_t pending_bytes = 0;    // kept telemetry batched or posted, not yet committed
  std::size_t pending_flights = 0;  // flights batched or posted, not yet committed
  std::uint64_t write_failures = 0;
  std::string first_error;
  int workers_left = std::max(1, options.workers);

  // Flights are posted to the writer in batches (one job, one transaction): a commit per flight
  // would rewrite the same index pages to the WAL for each.
  const std::size_t batch_flights = std::max<std::size_t>(1, options.batch_flights);
  const std::size_t batch_bytes = options.batch_bytes;
  const auto batch_interval = options.batch_interval;
  const std::size_t max_pending_flights = 4 * batch_flights;
  struct Landed {
    std::int64_t k;
    FlightStatus status;
    bool success;
  };
  struct Batch {
    std::vector<FlownFlight> flights;
    std::vector<Landed> landed;
    std::size_t bytes = 0;
    Clock::time_point started;
  };
  Batch batch;

  auto record_error = [&](const std::string& what) {  // mutex held
    ++write_failures;
    if (first_error.empty()) first_error = what;
  };
  // Takes the batch when it is due (or when `force`); the mutex must be held.
  auto take_batch = [&](bool force) -> std::optional<Batch> {
    if (batch.flights.empty()) return std::nullopt;
    if (!force && batch.flights.size() < batch_flights && batch.bytes < batch_bytes &&
        Clock::now() - batch.started < batch_interval)
      return std::nullopt;
    return std::exchange(batch, Batch{});
  };
  // Posts a batch (without the mutex: post blocks while the writer's queue is full).
  auto post_batch = [&](Batch b) {
    auto flights = std::make_shared<std::vector<FlownFlight>>(std::move(b.flights));
    auto job = [&plan, &sweep_id, flights](store::RunRepository& r) {
      record_flights(r, sweep_id, plan, std::move(*flights));
    };
    auto done = [&, landed = std::move(b.landed), bytes = b.bytes](std::exception_ptr e) {
      std::lock_guard lock(mutex);
      pending_bytes -= bytes;
      pending_flights -= landed.size();
      if (e) {
        try {
          std::rethrow_exception(e);
        } catch (const std::exception& ex) {
          record_error(ex.what());
        } catch (...) {
          record_error("unknown error");
        }
      } else {
        for (const Landed& l : landed) {
          ++progress.flights_done;
          if (++partial[l.k] == n_ctrl) {
            partial.erase(l.k);
            ++progress.cases_done;
          }
          ++(l.status == FlightStatus::completed  ? progress.completed
             : l.status == FlightStatus::diverged ? progress.diverged
             : l.status == FlightStatus::grounded ? progress.grounded
                                                  : progress.crashed);
          if (l.success) ++progress.successes;
        }
      }
      changed.notify_all();
    };
    const std::size_t n = flights->size();
    if (!writer.post(std::move(job), std::move(done))) {
      std::lock_guard lock(mutex);
      pending_bytes -= b.bytes;
      pending_flights -= n;
      record_error("the store writer is closed");
      return false;
    }
    return true;
  };

  std::atomic<std::int64_t> next{0};
  auto cancelled = [&] { return options.cancel && options.cancel->load(std::memory_order_relaxed); };
  const FlyOptions fly{options.cancel, options.version, options.git_commit};

  // The next flight not yet recorded: false when there is none left or the sweep is cancelled.
  auto pick_next = [&](std::int64_t& k, int& c) -> bool {
    while (!cancelled()) {
      const std::int64_t f = next.fetch_add(1);
      if (f >= total) return false;
      k = shard.index + (f / n_ctrl) * shard.count;
      c = static_cast<int>(f % n_ctrl);
      if (!std::binary_search(recorded.begin(), recorded.end(), k * n_ctrl + c)) return true;
    }
    return false;
  };
  // A landed flight joins the batch (waiting while too much is in the air): false when a
  // write failed.
  auto land = [&](std::int64_t k, FlownFlight flown) -> bool {
    const std::size_t bytes = flown.kept ? flown.kept->rows.data.size() * sizeof(double) : 0;
    std::optional<Batch> due;
    {
      std::unique_lock lock(mutex);
      // Back-pressure: a few batches in the air at most, whatever the writer's queue holds.
      changed.wait(lock, [&] {
        return (pending_bytes == 0 || pending_bytes + bytes <= options.max_pending_bytes) &&
               pending_flights < max_pending_flights;
      });
      pending_bytes += bytes;
      ++pending_flights;
      if (batch.flights.empty()) batch.started = Clock::now();
      batch.landed.push_back({k, flown.record.status, flown.record.success});
      batch.flights.push_back(std::move(flown));
      batch.bytes += bytes;
      due = take_batch(false);
    }
    return !due || post_batch(std::move(*due));
  };
  auto write_failed = [&](const char* what) {
    std::lock_guard lock(mutex);
    record_error(what);
  };
  // Flies the next flight not yet recorded, whole; false when there is none left, the sweep
  // is cancelled, or a write failed.
  auto fly_next = [&]() -> bool {
    try {
      std::int64_t k = 0;
      int c = 0;
      if (!pick_next(k, c)) return false;
      std::optional<FlownFlight> flown = fly_flight(plan, k, c, fly);
      return flown && land(k, std::move(*flown));
    } catch (const std::exception& e) {
      write_failed(e.what());
    }
    return false;
  };
  auto worker_done = [&] {
    std::lock_guard lock(mutex);
    --workers_left;
    changed.notify_all();
  };

  const int n_workers = std::max(1, options.workers);
  std::vector<std::thread> threads;
  if (options.post_chain) {
    // A chain flies its flight a step of about chunk_budget at a time (the step count follows
    // the flight's measured speed), and yields when it lands.
    struct ChainState {
      std::unique_ptr<FlightInFlight> flight;
      std::int64_t k = 0;
      long long steps = 256;
    };
    const double budget_s = std::chrono::duration<double>(options.chunk_budget).count();
    // budget_s goes by value: the chains outlive this block (run_sweep waits for them below).
    auto make_chain = [&] {  // each chain its own state
      return [&, budget_s, state = std::make_shared<ChainState>()](bool stop) -> engine::ChainStep {
        ChainState& st = *state;
        try {
          if (stop || cancelled()) {
            st.flight.reset();
            worker_done();
            return engine::ChainStep::done;
          }
          if (!st.flight) {
            int c = 0;
            if (!pick_next(st.k, c)) {
              worker_done();
              return engine::ChainStep::done;
            }
            st.flight = std::make_unique<FlightInFlight>(plan, st.k, c, fly);
          }
          const auto t0 = Clock::now();
          if (!st.flight->advance(st.steps)) {
            const double spent = std::chrono::duration<double>(Clock::now() - t0).count();
            if (spent > 0)
              st.steps = std::clamp<long long>(
                  static_cast<long long>(static_cast<double>(st.steps) * budget_s / spent), 16, 1 << 20);
            return engine::ChainStep::more;
          }
          FlownFlight flown = st.flight->land();
          st.flight.reset();
          if (land(st.k, std::move(flown))) return engine::ChainStep::yield;
        } catch (const std::exception& e) {
          write_failed(e.what());
        }
        st.flight.reset();
        worker_done();
        return engine::ChainStep::done;
      };
    };
    for (int i = 0; i < n_workers; ++i)
      if (!options.post_chain(make_chain())) worker_done();
  } else {
    for (int i = 0; i < n_workers; ++i)
      threads.emplace_back([&] {
        while (fly_next()) {
        }
        worker_done();
      });
  }
  auto snapshot = [&] {
    SweepProgress p = progress;
    p.elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
    const auto flown = p.flights_done - p.flights_resumed;
    p.rate = p.elapsed_s > 0 ? static_cast<double>(flown) / p.elapsed_s : 0.0;
    return p;
  };
  {
    std::unique_lock lock(mutex);
    auto last_progress = Clock::now();
    while (workers_left > 0) {
      changed.wait_for(lock, std::min<std::chrono::milliseconds>(options.progress_interval, batch_interval));
      if (auto due = take_batch(false)) {
        lock.unlock();
        post_batch(std::move(*due));
        lock.lock();
      }
      if (options.progress && Clock::now() - last_progress >= options.progress_interval) {
        last_progress = Clock::now();
        const SweepProgress p = snapshot();
        lock.unlock();
        options.progress(p);
        lock.lock();
      }
    }
  }
  for (auto& t : threads) t.join();
  std::optional<Batch> rest;
  {
    std::lock_guard lock(mutex);
    rest = take_batch(true);
  }
  if (rest) post_batch(std::move(*rest));
  writer.flush();

  RunSummary summary;
  {
    std::lock_guard lock(mutex);
    summary.progress = snapshot();
    summary.error = first_error;
    if (write_failures > 0)
      summary.status = RunStatus::failed;
    else if (summary.progress.flights_done < total)
      summary.status = cancelled() ? RunStatus::cancelled : RunStatus::failed;
    else
      summary.status = RunStatus::completed;
    if (summary.status == RunStatus::failed && summary.error.empty())
      summary.error = "only " + std::to_string(summary.progress.flights_done) + " of " +
                      std::to_string(total) + " flights were recorded";
  }
  const RunStatus final_status = summary.status;
  const std::optional<std::string> error =
      summary.error.empty() ? std::nullopt : std::optional<std::string>(summary.error);
  writer
      .submit([&](store::RunRepository& r) {
        SweepRepository(r.database())
            .set_status(sweep_id, final_status, error, nothing_left ? Timing::keep : Timing::now);
        return true;
      })
      .get();
  if (options.progress) options.progress(summary.progress);
  return summary;
}

}  // namespace octosim::sweep
