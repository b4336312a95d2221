// Readers on their own connections while the one writer commits: what they may see.

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "store/reader_pool.hpp"
#include "store/run_id.hpp"
#include "store/store.hpp"
#include "store_test_util.hpp"

namespace octosim::store {
namespace {

using nlohmann::json;
using testing::make_chunk;
using testing::TempDir;

constexpr int kCols = 8;
constexpr std::size_t kChunkRows = 200;
constexpr int kChunks = 5;
constexpr std::size_t kFinalRows = 3000;  // a big last chunk: a long final transaction
constexpr std::size_t kTotalRows = kChunks * kChunkRows + kFinalRows;

struct Observed {
  std::atomic<int> completed{0};   // completed runs checked
  std::atomic<int> partial{0};     // running runs seen with some rows
  std::atomic<int> violations{0};  // completed without its metrics or all its rows
  std::atomic<int> exceptions{0};  // any error surfacing in a reader (SQLITE_BUSY...)
  std::string first_problem;
  std::mutex mutex;
  void problem(const std::string& what) {
    std::lock_guard lock(mutex);
    if (first_problem.empty()) first_problem = what;
  }
};

// One reader's pass over the runs: every completed run must be whole.
void check_runs(RunRepository& repo, Observed& seen) {
  const ListPage page = repo.list_runs({.limit = 100});
  for (const RunRecord& listed : page.runs) {
    if (listed.status == RunStatus::completed &&
        (!listed.metrics || listed.telemetry_rows != static_cast<std::int64_t>(kTotalRows))) {
      ++seen.violations;
      seen.problem("list: completed run " + listed.id + " without metrics or rows");
    }
    // get_run then read_telemetry, each its own snapshot, the way the REST API reads.
    const auto run = repo.get_run(listed.id);
    if (!run) continue;
    const TelemetryChunk rows = repo.read_telemetry(run->id);
    if (run->status == RunStatus::completed) {
      ++seen.completed;
      const bool whole = run->metrics && run->metrics->value("steps", 0) == static_cast<int>(kTotalRows) &&
                         rows.n_rows() == kTotalRows &&
                         run->telemetry_rows == static_cast<std::int64_t>(kTotalRows);
      if (!whole) {
        ++seen.violations;
        seen.problem("completed run " + run->id + " has " + std::to_string(rows.n_rows()) + " rows");
      }
    } else if (!rows.empty()) {
      ++seen.partial;
    }
  }
}

constexpr int kRuns = 12;

// Writes kRuns runs (chunks, progress, then finish with a big final chunk and metrics) through
// `repo_op`, which runs a repository call on the writer connection, while three reader threads
// check every run they see. Returns what the readers saw.
template <class WriteOp>
void race_readers_against(ReaderPool& pool, WriteOp repo_op, Observed& seen) {
  std::atomic<bool> writing{true};
  std::vector<std::thread> readers;
  for (int k = 0; k < 3; ++k)
    readers.emplace_back([&] {
      while (writing.load()) {
        try {
          pool.with([&](RunRepository& repo) { check_runs(repo, seen); });
        } catch (const std::exception& e) {
          ++seen.exceptions;
          seen.problem(e.what());
        }
      }
    });
  for (int i = 0; i < kRuns; ++i) {
    RunRecord r;
    r.id = new_run_id();
    r.status = RunStatus::running;
    r.columns.assign(kCols, "c");
    repo_op([r](RunRepository& repo) { repo.create_run(r); });
    double t = 0.0;
    for (int c = 0; c < kChunks; ++c, t += static_cast<double>(kChunkRows)) {
      repo_op([id = r.id, t, i](RunRepository& repo) {
        repo.append_telemetry(id, make_chunk(kChunkRows, kCols, t, 1.0, static_cast<std::uint64_t>(i)));
      });
      repo_op([id = r.id, t, c](RunRepository& repo) {
        repo.update_progress(id, (c + 1.0) / (kChunks + 1.0), t);
      });
    }
    repo_op([id = r.id, t, i](RunRepository& repo) {
      RunFinish f;
      f.status = RunStatus::completed;
      f.metrics = json{{"steps", kTotalRows}};
      f.final_chunk = make_chunk(kFinalRows, kCols, t, 1.0, static_cast<std::uint64_t>(i));
      repo.finish_run(id, f);
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(5));  // let readers look at it
  }
  writing = false;
  for (auto& th : readers) th.join();
}

// finish_run alone, called in autocommit mode on a writer connection, must be atomic.
TEST(ConcurrencyTest, FinishRunIsAtomicForReaders) {
  TempDir dir;
  Database writer = Database::open(dir / "octosim.db", source_migrations_dir());
  RunRepository repo(writer);
  ReaderPool pool(dir / "octosim.db", 3);
  Observed seen;
  race_readers_against(
      pool, [&](auto op) { op(repo); }, seen);
  EXPECT_EQ(seen.violations.load(), 0) << seen.first_problem;
  EXPECT_EQ(seen.exceptions.load(), 0) << seen.first_problem;
  EXPECT_GT(seen.completed.load(), 0);
  EXPECT_EQ(repo.count_by_status().at(RunStatus::completed), kRuns);
}

// The same through the StoreWriter thread, one job a transaction.
TEST(ConcurrencyTest, ReadersNeverSeeACompletedRunWithMissingDataThroughTheWriter) {
  TempDir dir;
  StoreOptions options;
  options.readers = 3;
  options.writer.max_batch = 1;
  Store store(dir / "octosim.db", options);
  Observed seen;
  race_readers_against(
      store.readers(), [&](auto op) { store.writer().post(op); }, seen);
  store.writer().flush();
  EXPECT_EQ(seen.violations.load(), 0) << seen.first_problem;
  EXPECT_EQ(seen.exceptions.load(), 0) << seen.first_problem;
  EXPECT_EQ(store.writer().stats().jobs_failed, 0u);
  EXPECT_LE(store.readers().open_connections(), 3u);
  store.readers().with(
      [&](RunRepository& repo) { EXPECT_EQ(repo.count_by_status().at(RunStatus::completed), kRuns); });
}

TEST(ConcurrencyTest, ManyReaderThreadsShareABoundedPool) {
  TempDir dir;
  StoreOptions options;
  options.readers = 2;
  Store store(dir / "octosim.db", options);
  const std::string id = store.writer()
                             .submit([](RunRepository& repo) {
                               RunRecord r;
                               r.status = RunStatus::running;
                               return repo.create_run(r);
                             })
                             .get();
  std::atomic<int> failures{0}, reads{0};
  std::atomic<bool> writing{true};
  std::vector<std::thread> threads;
  for (int k = 0; k < 8; ++k)
    threads.emplace_back([&] {
      for (int n = 0; n < 50 || writing.load(); ++n) {
        try {
          const std::size_t rows = store.readers().with([&](RunRepository& repo) {
            repo.count_by_status();
            repo.events(id);
            return repo.read_telemetry(id).n_rows();
          });
          (void)rows;
          ++reads;
        } catch (...) {
          ++failures;
        }
      }
    });
  for (int c = 0; c < 200; ++c) {
    store.writer().append_telemetry(id, make_chunk(50, 4, c * 50.0, 1.0));
    store.writer().add_event(id, {c * 50.0, "tick", json::object()});
  }
  store.writer().flush();
  writing = false;
  for (auto& th : threads) th.join();
  EXPECT_EQ(failures.load(), 0);
  EXPECT_GE(reads.load(), 400);
  EXPECT_LE(store.readers().open_connections(), 2u);
  EXPECT_EQ(store.readers().with([&](RunRepository& repo) { return repo.read_telemetry(id).n_rows(); }),
            10000u);
}

}  // namespace
}  // namespace octosim::store
