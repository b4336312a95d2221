#include "store/store_writer.hpp"

#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <sqlite3.h>

#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <vector>

namespace octosim::store {

namespace {

std::string describe(std::exception_ptr e) {
  try {
    std::rethrow_exception(e);
  } catch (const std::exception& ex) {
    return ex.what();
  } catch (...) {
    return "unknown exception";
  }
}

WriterOptions normalised(WriterOptions o) {
  if (!o.log) o.log = log_to_stderr;
  if (!o.clock) o.clock = unix_now;
  if (o.queue_capacity == 0) o.queue_capacity = 1;
  if (o.max_batch == 0) o.max_batch = 1;
  return o;
}

}  // namespace

void log_to_stderr(const std::string& message) {
  std::fprintf(stderr, "octosim store: %s\n", message.c_str());
}

StoreWriter::StoreWriter(Database db, WriterOptions options)
    : options_(normalised(std::move(options))),
      db_(std::move(db)),
      repo_(db_, options_.clock),
      thread_([this] { run_loop(); }) {}

StoreWriter::~StoreWriter() {
  close();
}

void StoreWriter::close() {
  {
    std::lock_guard lock(mutex_);
    closing_ = true;
  }
  not_empty_.notify_all();
  not_full_.notify_all();
  if (thread_.joinable() && thread_.get_id() != std::this_thread::get_id()) thread_.join();
}

bool StoreWriter::enqueue(Job job, bool block) {
  std::unique_lock lock(mutex_);
  if (block) not_full_.wait(lock, [&] { return closing_ || queue_.size() < options_.queue_capacity; });
  if (closing_ || queue_.size() >= options_.queue_capacity) return false;
  queue_.push_back(std::move(job));
  stats_.queued = queue_.size();
  lock.unlock();
  not_empty_.notify_one();
  return true;
}

bool StoreWriter::post(std::function<void(RunRepository&)> work) {
  return enqueue({std::move(work), {}, false, true}, true);
}

bool StoreWriter::post(std::function<void(RunRepository&)> work,
                       std::function<void(std::exception_ptr)> done) {
  return enqueue({std::move(work), std::move(done), false, true}, true);
}

bool StoreWriter::try_post(std::function<void(RunRepository&)> work) {
  return enqueue({std::move(work), {}, false, true}, false);
}

void StoreWriter::flush() {
  auto promise = std::make_shared<std::promise<void>>();
  std::future<void> done = promise->get_future();
  Job marker{[](RunRepository&) {}, [promise](std::exception_ptr) { promise->set_value(); }, false, false};
  if (!enqueue(std::move(marker), true)) {
    // Closed: close() has drained (or is draining) the queue; wait for the thread to end.
    if (thread_.joinable() && thread_.get_id() != std::this_thread::get_id()) close();
    return;
  }
  done.wait();
}

WriterStats StoreWriter::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

void StoreWriter::report(const std::string& what, std::exception_ptr e) noexcept {
  try {
    const std::string msg = what + ": " + describe(e);
    {
      std::lock_guard lock(mutex_);
      stats_.last_error = msg;
    }
    options_.log(msg);
  } catch (...) {
  }
}

bool StoreWriter::create_run(RunRecord run) {
  if (run.id.empty()) throw std::invalid_argument("StoreWriter::create_run: set run.id (new_run_id())");
  return post([run = std::move(run)](RunRepository& repo) { repo.create_run(run); });
}

bool StoreWriter::mark_running(std::string run_id) {
  return post([this, id = std::move(run_id)](RunRepository& repo) {
    if (!repo.mark_running(id)) options_.log("mark_running: run " + id + " is not queued");
  });
}

bool StoreWriter::update_progress(std::string run_id, double progress, double sim_time) {
  return post([id = std::move(run_id), progress, sim_time](RunRepository& repo) {
    repo.update_progress(id, progress, sim_time);  // false once finished: harmless
  });
}

bool StoreWriter::append_telemetry(std::string run_id, TelemetryChunk chunk) {
  return post([this, id = std::move(run_id), chunk = std::move(chunk)](RunRepository& repo) {
    if (!repo.append_telemetry(id, chunk))
      options_.log("append_telemetry: run " + id + " is missing or finished");
  });
}

bool StoreWriter::add_event(std::string run_id, EventRecord event) {
  return post([this, id = std::move(run_id), event = std::move(event)](RunRepository& repo) {
    if (!repo.add_event(id, event)) options_.log("add_event: no run " + id);
  });
}

bool StoreWriter::finish_run(std::string run_id, RunFinish finish,
                             std::function<void(std::exception_ptr)> committed) {
  const bool posted = post(
      [this, id = std::move(run_id), finish = std::move(finish)](RunRepository& repo) {
        try {
          if (!repo.finish_run(id, finish))
            options_.log("finish_run: run " + id + " is missing or already finished");
        } catch (const std::invalid_argument& e) {
          // A final chunk the store refuses must not leave the run `running` for ever: it ends
          // without those rows, and says so.
          options_.log("finish_run: run " + id + ": final rows refused (" + e.what() +
                       "); finishing without them");
          RunFinish bare = finish;
          bare.final_chunk = {};
          bare.reason = (finish.reason ? *finish.reason + "; " : std::string()) +
                        "the last telemetry rows were refused";
          if (!repo.finish_run(id, bare))
            options_.log("finish_run: run " + id + " is missing or already finished");
        }
      },
      std::move(committed));
  if (posted && options_.retention.enabled()) {
    Job retention{[policy = options_.retention](RunRepository& repo) { repo.enforce_retention(policy); },
                  {},
                  true,
                  true};
    enqueue(std::move(retention), true);
  }
  return posted;
}

void StoreWriter::run_loop() noexcept {
  std::deque<Job> batch;
  bool idle_trimmed = true;
  auto last_trim = std::chrono::steady_clock::now();
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      auto ready = [&] { return closing_ || !queue_.empty(); };
      if (!idle_trimmed && !ready() &&
          !not_empty_.wait_until(lock, last_trim + std::chrono::seconds(1), ready)) {
        // The queue has drained (a burst of runs' rows is on disk) and no work came for a while:
        // give back the memory those rows held (glibc keeps freed small blocks), at most once a
        // second.
        lock.unlock();
#ifdef __GLIBC__
        malloc_trim(0);
#endif
        idle_trimmed = true;
        last_trim = std::chrono::steady_clock::now();
        lock.lock();
      }
      not_empty_.wait(lock, ready);
      idle_trimmed = false;
      if (queue_.empty()) break;  // closing and drained
      // A standalone job goes alone; otherwise take jobs up to the next standalone one.
      if (queue_.front().standalone) {
        batch.push_back(std::move(queue_.front()));
        queue_.pop_front();
      } else {
        while (!queue_.empty() && !queue_.front().standalone && batch.size() < options_.max_batch) {
          batch.push_back(std::move(queue_.front()));
          queue_.pop_front();
        }
      }
      stats_.queued = queue_.size();
    }
    not_full_.notify_all();
    run_batch(batch);
    batch.clear();
  }
}

void StoreWriter::run_batch(std::deque<Job>& batch) noexcept {
  std::vector<std::exception_ptr> errors(batch.size());
  std::uint64_t commits = 0;
  if (batch.front().standalone) {
    try {
      batch.front().work(repo_);
    } catch (...) {
      errors[0] = std::current_exception();
      report("store job", errors[0]);
    }
  } else {
    std::size_t first_open = 0;  // first job of the transaction in progress
    auto begin = [&](std::size_t i) {
      first_open = i;
      // busy_timeout already waits; a lock held longer (another process) gets a few more tries.
      for (int attempt = 0;; ++attempt) {
        try {
          db_.exec("BEGIN IMMEDIATE");
          return;
        } catch (const StoreError& e) {
          if ((e.code() & 0xff) != SQLITE_BUSY || attempt >= 2) throw;
          report("store busy, retrying", std::current_exception());
        }
      }
    };
    try {
      begin(0);
      for (std::size_t i = 0; i < batch.size(); ++i) {
        try {
          Transaction savepoint(db_);
          batch[i].work(repo_);
          savepoint.commit();
        } catch (...) {
          errors[i] = std::current_exception();
          report("store job", errors[i]);
          if (db_.in_autocommit()) {
            // SQLite rolled the whole transaction back (I/O error, disk full...): the jobs
            // before this one are lost too. Go on with a new transaction.
            for (std::size_t j = first_open; j < i; ++j)
              if (!errors[j]) errors[j] = errors[i];
            begin(i + 1);
          }
        }
      }
      db_.exec("COMMIT");
      ++commits;
    } catch (...) {
      const std::exception_ptr e = std::current_exception();
      report("store commit", e);
      for (std::size_t j = first_open; j < batch.size(); ++j)
        if (!errors[j]) errors[j] = e;
      try {
        if (!db_.in_autocommit()) db_.exec("ROLLBACK");
      } catch (...) {
      }
    }
  }
  std::uint64_t done = 0, failed = 0;
  for (std::size_t i = 0; i < batch.size(); ++i)
    if (batch[i].counted) ++(errors[i] ? failed : done);
  {
    std::lock_guard lock(mutex_);  // before the callbacks: flush() returns to up-to-date stats
    stats_.jobs_done += done;
    stats_.jobs_failed += failed;
    stats_.commits += commits;
  }
  for (std::size_t i = 0; i < batch.size(); ++i) {
    if (batch[i].done) {
      try {
        batch[i].done(errors[i]);
      } catch (...) {
        report("store job callback", std::current_exception());
      }
    }
  }
}

// --- TelemetryWriter --------------------------------------------------------------------------

TelemetryWriter::TelemetryWriter(StoreWriter& writer, std::string run_id, int n_cols,
                                 std::size_t rows_per_chunk)
    : writer_(writer),
      run_id_(std::move(run_id)),
      n_cols_(n_cols),
      rows_per_chunk_(std::max<std::size_t>(rows_per_chunk, 1)) {
  if (n_cols <= 0) throw std::invalid_argument("TelemetryWriter: n_cols must be > 0");
  buffer_.n_cols = n_cols;
  buffer_.data.reserve(rows_per_chunk_ * static_cast<std::size_t>(n_cols));
}

void TelemetryWriter::add_row(std::span<const double> row) {
  if (row.size() != static_cast<std::size_t>(n_cols_))
    throw std::invalid_argument("TelemetryWriter: row of " + std::to_string(row.size()) +
                                " values, expected " + std::to_string(n_cols_));
  buffer_.append_row(row);
  ++rows_added_;
  if (buffer_.n_rows() >= rows_per_chunk_) flush();
}

void TelemetryWriter::flush() {
  if (buffer_.empty()) return;
  TelemetryChunk chunk;
  chunk.n_cols = n_cols_;
  chunk.data.reserve(rows_per_chunk_ * static_cast<std::size_t>(n_cols_));
  std::swap(chunk, buffer_);
  writer_.append_telemetry(run_id_, std::move(chunk));
}

bool TelemetryWriter::finish(RunFinish finish) {
  if (!finish.final_chunk.empty()) {
    if (finish.final_chunk.n_cols != n_cols_)
      throw std::invalid_argument("TelemetryWriter::finish: final chunk has the wrong number of columns");
    buffer_.data.insert(buffer_.data.end(), finish.final_chunk.data.begin(), finish.final_chunk.data.end());
  }
  finish.final_chunk = std::move(buffer_);
  buffer_ = TelemetryChunk{{}, n_cols_};
  return writer_.finish_run(run_id_, std::move(finish));
}

}  // namespace octosim::store
