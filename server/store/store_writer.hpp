#pragma once
/// The one writer: a thread owning the writer connection and a bounded queue of jobs.
///
/// The engine posts writes (telemetry chunks, events, status changes, finish) and goes on; the
/// thread runs them in posting order, several to a transaction (each job in its own savepoint,
/// so a failing job rolls back alone), and commits. A post blocks only while the queue is full
/// (back-pressure: telemetry is never dropped); try_post never blocks. flush() waits until
/// everything posted before it is committed. Destruction (or close()) drains the queue first.
/// No exception leaves the thread: a failed job is logged, counted in stats(), and reported to
/// its future when it has one.

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <type_traits>

#include "store/database.hpp"
#include "store/records.hpp"
#include "store/run_repository.hpp"

namespace octosim::store {

using LogFn = std::function<void(const std::string&)>;
/// Writes "octosim store: <message>" to stderr.
void log_to_stderr(const std::string& message);

struct WriterOptions {
  std::size_t queue_capacity = 256;  // jobs waiting; post() blocks beyond
  std::size_t max_batch = 64;        // jobs committed in one transaction
  RetentionPolicy retention;         // enforced after each finish_run, when enabled
  LogFn log = log_to_stderr;
  Clock clock = unix_now;
};

struct WriterStats {
  std::uint64_t jobs_done = 0;    // committed
  std::uint64_t jobs_failed = 0;  // threw, or their transaction failed to commit
  std::uint64_t commits = 0;
  std::size_t queued = 0;
  std::string last_error;
};

class StoreWriter {
 public:
  /// Takes the writer connection (opened by Database::open) and starts the thread.
  explicit StoreWriter(Database db, WriterOptions options = {});
  StoreWriter(const StoreWriter&) = delete;
  StoreWriter& operator=(const StoreWriter&) = delete;
  ~StoreWriter();

  // Fire-and-forget writes, applied in posting order. False once closed (nothing posted).
  // A refusal by the repository (e.g. finishing a finished run) is logged.
  bool create_run(RunRecord run);  // run.id must be set (new_run_id()) to refer to it later
  bool mark_running(std::string run_id);
  bool update_progress(std::string run_id, double progress, double sim_time);
  bool append_telemetry(std::string run_id, TelemetryChunk chunk);
  bool add_event(std::string run_id, EventRecord event);
  /// Final chunk, metrics and status in one transaction; then retention, if configured.
  /// `committed`, when given, is called on the writer thread once the finish is committed (or
  /// failed), before retention runs.
  bool finish_run(std::string run_id, RunFinish finish,
                  std::function<void(std::exception_ptr)> committed = {});

  /// Runs `f(RunRepository&)` on the writer thread inside the batch transaction; the future
  /// gets its result (or exception) once that transaction has committed. Do not wait on the
  /// future from inside another job.
  template <class F>
  auto submit(F f) -> std::future<std::invoke_result_t<F&, RunRepository&>>;

  /// A job run in the batch transaction (in a savepoint of its own).
  bool post(std::function<void(RunRepository&)> work);
  /// As post, and `done` is called on the writer thread once the job's transaction has
  /// committed (nullptr) or the job failed (its exception). Not called when this returns false.
  bool post(std::function<void(RunRepository&)> work, std::function<void(std::exception_ptr)> done);
  /// As post, but false at once when the queue is full.
  bool try_post(std::function<void(RunRepository&)> work);
  /// Waits until every job posted before it has committed (or failed). Never call it from a job.
  void flush();
  /// Drains the queue, commits and stops the thread; later posts return false. Idempotent.
  void close();

  WriterStats stats() const;

 private:
  struct Job {
    std::function<void(RunRepository&)> work;
    std::function<void(std::exception_ptr)> done;  // after commit (nullptr) or on failure
    bool standalone = false;                       // run outside any transaction (VACUUM, checkpoints)
    bool counted = true;                           // false for flush() markers, left out of stats()
  };
  bool enqueue(Job job, bool block);
  void run_loop() noexcept;
  void run_batch(std::deque<Job>& batch) noexcept;
  void report(const std::string& what, std::exception_ptr e) noexcept;

  WriterOptions options_;
  Database db_;
  RunRepository repo_;

  mutable std::mutex mutex_;
  std::condition_variable not_empty_;
  std::condition_variable not_full_;
  std::deque<Job> queue_;
  bool closing_ = false;
  WriterStats stats_;
  std::thread thread_;  // last: starts once everything above exists
};

template <class F>
auto StoreWriter::submit(F f) -> std::future<std::invoke_result_t<F&, RunRepository&>> {
  using R = std::invoke_result_t<F&, RunRepository&>;
  auto promise = std::make_shared<std::promise<R>>();
  auto result = std::make_shared<std::optional<std::conditional_t<std::is_void_v<R>, bool, R>>>();
  std::future<R> future = promise->get_future();
  Job job;
  job.work = [f = std::move(f), result](RunRepository& repo) mutable {
    if constexpr (std::is_void_v<R>) {
      f(repo);
      *result = true;
    } else {
      *result = f(repo);
    }
  };
  job.done = [promise, result](std::exception_ptr e) {
    if (e) {
      promise->set_exception(e);
    } else if constexpr (std::is_void_v<R>) {
      promise->set_value();
    } else {
      promise->set_value(std::move(**result));
    }
  };
  if (!enqueue(std::move(job), true))
    promise->set_exception(std::make_exception_ptr(StoreError(-1, "store writer is closed")));
  return future;
}

/// Buffers one run's recorded rows and posts them to a StoreWriter a chunk at a time.
/// Used by one thread (the run's), like the run itself.
class TelemetryWriter {
 public:
  TelemetryWriter(StoreWriter& writer, std::string run_id, int n_cols, std::size_t rows_per_chunk = 512);

  /// Buffers a row (n_cols values, t first); posts a chunk when rows_per_chunk are buffered
  /// (blocking only while the writer's queue is full). Throws std::invalid_argument on a
  /// row of the wrong size.
  void add_row(std::span<const double> row);
  /// Posts the buffered rows, if any (does not wait for the commit).
  void flush();
  /// Ends the run: the buffered rows (then finish.final_chunk's) go in its final chunk.
  bool finish(RunFinish finish);

  const std::string& run_id() const { return run_id_; }
  std::size_t rows_added() const { return rows_added_; }

 private:
  StoreWriter& writer_;
  std::string run_id_;
  int n_cols_;
  std::size_t rows_per_chunk_;
  TelemetryChunk buffer_;
  std::size_t rows_added_ = 0;
};

}  // namespace octosim::store
