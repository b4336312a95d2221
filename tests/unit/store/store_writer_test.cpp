#include "store/store_writer.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <latch>
#include <stdexcept>
#include <thread>

#include "store/reader_pool.hpp"
#include "store/run_id.hpp"
#include "store/store.hpp"
#include "store_test_util.hpp"

namespace octosim::store {
namespace {

using nlohmann::json;
using testing::bit_equal;
using testing::make_chunk;
using testing::TempDir;

constexpr int kCols = 4;

RunRecord run_record(RunStatus status = RunStatus::queued) {
  RunRecord r;
  r.id = new_run_id();
  r.status = status;
  r.columns = {"t", "a", "b", "c"};
  return r;
}

class StoreWriterTest : public ::testing::Test {
 protected:
  std::filesystem::path path() const { return dir_ / "octosim.db"; }
  Database open() { return Database::open(path(), source_migrations_dir()); }
  WriterOptions quiet() {
    WriterOptions o;
    o.log = [this](const std::string& m) {
      std::lock_guard lock(log_mutex_);
      log_.push_back(m);
    };
    return o;
  }
  std::vector<std::string> log() {
    std::lock_guard lock(log_mutex_);
    return log_;
  }

  TempDir dir_;
  std::mutex log_mutex_;
  std::vector<std::string> log_;
};

TEST_F(StoreWriterTest, PostedWritesAreVisibleToReadersAfterFlush) {
  StoreWriter writer(open(), quiet());
  ReaderPool readers(path(), 2);
  const RunRecord r = run_record();
  ASSERT_TRUE(writer.create_run(r));
  ASSERT_TRUE(writer.mark_running(r.id));
  std::vector<double> all;
  for (int i = 0; i < 10; ++i) {
    TelemetryChunk c = make_chunk(50, kCols, i * 50.0, 1.0, static_cast<std::uint64_t>(i));
    all.insert(all.end(), c.data.begin(), c.data.end());
    ASSERT_TRUE(writer.append_telemetry(r.id, std::move(c)));
  }
  ASSERT_TRUE(writer.add_event(r.id, {12.0, "gust", {{"duration", 1.0}}}));
  ASSERT_TRUE(writer.update_progress(r.id, 0.5, 250.0));
  writer.flush();
  readers.with([&](RunRepository& repo) {
    const auto run = repo.get_run(r.id);
    ASSERT_TRUE(run);
    EXPECT_EQ(run->status, RunStatus::running);
    EXPECT_DOUBLE_EQ(run->progress, 0.5);
    EXPECT_TRUE(bit_equal(repo.read_telemetry(r.id).data, all));
    EXPECT_EQ(repo.events(r.id).size(), 1u);
  });
  const WriterStats s = writer.stats();
  EXPECT_EQ(s.jobs_failed, 0u);
  EXPECT_GE(s.jobs_done, 14u);
  EXPECT_LT(s.commits, s.jobs_done);  // batched
  EXPECT_TRUE(log().empty());
}

TEST_F(StoreWriterTest, SubmitReturnsAfterCommitAndCarriesExceptions) {
  StoreWriter writer(open(), quiet());
  ReaderPool readers(path(), 1);
  std::future<std::string> id =
      writer.submit([](RunRepository& repo) { return repo.create_run(run_record()); });
  const std::string got = id.get();
  // Committed by the time the future is ready: a separate connection sees it.
  EXPECT_TRUE(readers.with([&](RunRepository& repo) { return repo.get_run(got).has_value(); }));

  std::future<int> bad = writer.submit([](RunRepository&) -> int { throw std::runtime_error("nope"); });
  EXPECT_THROW(bad.get(), std::runtime_error);
  std::future<void> v = writer.submit([](RunRepository&) {});
  EXPECT_NO_THROW(v.get());
  writer.flush();
  EXPECT_EQ(writer.stats().jobs_failed, 1u);
  EXPECT_NE(writer.stats().last_error.find("nope"), std::string::npos);
}

TEST_F(StoreWriterTest, FailingJobRollsBackAloneInItsBatch) {
  StoreWriter writer(open(), quiet());
  const RunRecord a = run_record(), b = run_record(), c = run_record();
  // Hold the thread so that the three jobs below land in one batch.
  std::latch go(1);
  writer.post([&](RunRepository&) { go.wait(); });
  writer.create_run(a);
  writer.post([&](RunRepository& repo) {
    repo.create_run(b);                               // written...
    throw std::runtime_error("fails after a write");  // ...then undone with its savepoint
  });
  writer.create_run(c);
  go.count_down();
  writer.flush();
  Database reader = Database::open_reader(path());
  RunRepository repo(reader);
  EXPECT_TRUE(repo.get_run(a.id));
  EXPECT_FALSE(repo.get_run(b.id));
  EXPECT_TRUE(repo.get_run(c.id));
  EXPECT_EQ(writer.stats().jobs_failed, 1u);
  ASSERT_FALSE(log().empty());
}

TEST_F(StoreWriterTest, RefusalsAreLoggedNotThrown) {
  StoreWriter writer(open(), quiet());
  writer.append_telemetry("missing", make_chunk(1, kCols, 0, 1));
  writer.finish_run("missing", {.status = RunStatus::completed});
  writer.append_telemetry("missing", TelemetryChunk{{1.0, 2.0, 3.0}, 2});  // ragged: throws inside
  writer.flush();
  EXPECT_EQ(log().size(), 3u);
  EXPECT_EQ(writer.stats().jobs_failed, 1u);
}

TEST_F(StoreWriterTest, TryPostFailsWhenQueueFullAndPostWaits) {
  WriterOptions o = quiet();
  o.queue_capacity = 4;
  StoreWriter writer(open(), o);
  std::latch started(1), go(1);
  ASSERT_TRUE(writer.post([&](RunRepository&) {
    started.count_down();
    go.wait();
  }));
  started.wait();  // the thread holds the first job; the queue is empty
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(writer.try_post([](RunRepository&) {}));
  EXPECT_FALSE(writer.try_post([](RunRepository&) {}));
  EXPECT_EQ(writer.stats().queued, 4u);

  std::atomic<bool> posted{false};
  std::thread blocked([&] {
    writer.post([](RunRepository&) {});
    posted = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_FALSE(posted.load());  // back-pressure, not a drop
  go.count_down();
  blocked.join();
  EXPECT_TRUE(posted.load());
  writer.flush();
  EXPECT_EQ(writer.stats().jobs_done, 6u);
}

TEST_F(StoreWriterTest, CloseDrainsTheQueue) {
  const RunRecord r = run_record(RunStatus::running);
  {
    StoreWriter writer(open(), quiet());
    writer.create_run(r);
    for (int i = 0; i < 200; ++i) writer.append_telemetry(r.id, make_chunk(10, kCols, i * 10.0, 1.0));
    writer.finish_run(r.id, {.status = RunStatus::completed, .metrics = json{{"steps", 2000}}});
  }  // destructor: drain, commit, join
  Database db = open();
  RunRepository repo(db);
  const auto run = repo.get_run(r.id);
  ASSERT_TRUE(run);
  EXPECT_EQ(run->status, RunStatus::completed);
  EXPECT_EQ(repo.read_telemetry(r.id).n_rows(), 2000u);
}

TEST_F(StoreWriterTest, PostAfterCloseIsRefused) {
  StoreWriter writer(open(), quiet());
  writer.close();
  EXPECT_FALSE(writer.post([](RunRepository&) {}));
  EXPECT_FALSE(writer.create_run(run_record()));
  EXPECT_THROW(writer.submit([](RunRepository&) { return 1; }).get(), StoreError);
  writer.flush();  // returns at once
  writer.close();  // idempotent
}

TEST_F(StoreWriterTest, RetentionRunsAfterFinish) {
  WriterOptions o = quiet();
  o.retention.max_runs = 2;
  StoreWriter writer(open(), o);
  const RunRecord live = run_record(RunStatus::running);  // the oldest, and unfinished
  writer.create_run(live);
  std::vector<RunRecord> runs;
  for (int i = 0; i < 5; ++i) {
    runs.push_back(run_record(RunStatus::running));
    writer.create_run(runs.back());
    writer.finish_run(runs.back().id, {.status = RunStatus::completed});
  }
  writer.flush();
  ReaderPool readers(path(), 1);
  readers.with([&](RunRepository& repo) {
    EXPECT_EQ(repo.count_runs(), 2);
    EXPECT_TRUE(repo.get_run(live.id));
    EXPECT_TRUE(repo.get_run(runs[4].id));
  });
}

TEST_F(StoreWriterTest, TelemetryWriterChunksRowsAndFinishesAtomically) {
  StoreWriter writer(open(), quiet());
  const RunRecord r = run_record(RunStatus::running);
  writer.create_run(r);
  TelemetryWriter tw(writer, r.id, kCols, 100);
  const TelemetryChunk rows = make_chunk(1234, kCols, 0.0, 0.01, 7);
  for (std::size_t i = 0; i < rows.n_rows(); ++i) tw.add_row(rows.row(i));
  EXPECT_THROW(tw.add_row(std::vector<double>(kCols + 1, 0.0)), std::invalid_argument);
  writer.flush();
  ReaderPool readers(path(), 1);
  EXPECT_EQ(readers.with([&](RunRepository& repo) { return repo.read_telemetry(r.id).n_rows(); }), 1200u);
  ASSERT_TRUE(tw.finish({.status = RunStatus::completed, .metrics = json{{"steps", 1234}}}));
  writer.flush();
  readers.with([&](RunRepository& repo) {
    EXPECT_EQ(repo.get_run(r.id)->status, RunStatus::completed);
    EXPECT_TRUE(bit_equal(repo.read_telemetry(r.id).data, rows.data));
    Statement s = repo.database().prepare("SELECT COUNT(*) FROM telemetry_chunks");
    ASSERT_TRUE(s.step());
    EXPECT_EQ(s.column_int(0), 13);  // 12 full chunks and the final 34 rows
  });
  EXPECT_EQ(tw.rows_added(), 1234u);
}

TEST_F(StoreWriterTest, StoreMarksLeftoversInterruptedAtOpen) {
  std::string queued, running, done;
  {
    Store store(path(), {.writer = quiet()});
    EXPECT_EQ(store.interrupted_at_open(), 0);
    queued = store.writer().submit([](RunRepository& repo) { return repo.create_run(run_record()); }).get();
    running = store.writer()
                  .submit([](RunRepository& repo) { return repo.create_run(run_record(RunStatus::running)); })
                  .get();
    done = store.writer()
               .submit([](RunRepository& repo) {
                 const std::string id = repo.create_run(run_record(RunStatus::running));
                 repo.finish_run(id, {.status = RunStatus::completed});
                 return id;
               })
               .get();
  }
  Store store(path(), {.writer = quiet()});
  EXPECT_EQ(store.interrupted_at_open(), 2);
  store.readers().with([&](RunRepository& repo) {
    EXPECT_EQ(repo.get_status(queued), RunStatus::interrupted);
    EXPECT_EQ(repo.get_status(running), RunStatus::interrupted);
    EXPECT_EQ(repo.get_status(done), RunStatus::completed);
  });
}

TEST_F(StoreWriterTest, LockHeldByAnotherProcessIsWaitedOutOrReported) {
  StoreWriter writer(Database::open(path(), source_migrations_dir(), {.busy_timeout_ms = 60}), quiet());
  Database other = Database::open(path(), source_migrations_dir());  // e.g. a sqlite3 shell
  const RunRecord a = run_record(), b = run_record(), c = run_record();

  // Held a little longer than one busy_timeout: the writer tries again and gets through.
  other.exec("BEGIN IMMEDIATE");
  writer.create_run(a);
  std::this_thread::sleep_for(std::chrono::milliseconds(90));
  other.exec("COMMIT");
  writer.flush();
  EXPECT_EQ(writer.stats().jobs_failed, 0u);

  // Held far longer: the job fails, is reported, and the writer goes on with the next ones.
  other.exec("BEGIN IMMEDIATE");
  writer.create_run(b);
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  other.exec("COMMIT");
  writer.create_run(c);
  writer.flush();
  EXPECT_EQ(writer.stats().jobs_failed, 1u);
  EXPECT_NE(writer.stats().last_error.find("locked"), std::string::npos) << writer.stats().last_error;
  RunRepository repo(other);
  EXPECT_TRUE(repo.get_run(a.id));
  EXPECT_FALSE(repo.get_run(b.id));
  EXPECT_TRUE(repo.get_run(c.id));
}

}  // namespace
}  // namespace octosim::store

namespace octosim::store {
namespace {

TEST_F(StoreWriterTest, FinishWithRefusedRowsStillEndsTheRun) {
  StoreWriter writer(open(), quiet());
  ReaderPool readers(path(), 1);
  const RunRecord r = run_record();
  ASSERT_TRUE(writer.create_run(r));
  ASSERT_TRUE(writer.mark_running(r.id));
  ASSERT_TRUE(writer.append_telemetry(r.id, make_chunk(10, kCols, 100.0, 1.0, 1)));
  RunFinish f;
  f.status = RunStatus::completed;
  f.metrics = json{{"steps", 7}};
  f.final_chunk = make_chunk(5, kCols, 0.0, 1.0, 2);  // t runs backwards: the store refuses it
  ASSERT_TRUE(writer.finish_run(r.id, std::move(f)));
  writer.flush();
  readers.with([&](RunRepository& repo) {
    const auto run = repo.get_run(r.id);
    ASSERT_TRUE(run);
    EXPECT_EQ(run->status, RunStatus::completed);  // not left running
    ASSERT_TRUE(run->metrics);
    EXPECT_EQ((*run->metrics)["steps"], 7);
    ASSERT_TRUE(run->error);
    EXPECT_NE(run->error->find("refused"), std::string::npos);
    EXPECT_EQ(repo.read_telemetry(r.id).n_rows(), 10u);
  });
  EXPECT_FALSE(log().empty());
}

}  // namespace
}  // namespace octosim::store
