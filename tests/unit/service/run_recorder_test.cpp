#include "service/run_recorder.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <thread>

#include "store/run_id.hpp"
#include "store/store.hpp"

namespace octosim::service {
namespace {

namespace fs = std::filesystem;

class RunRecorderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("octosim_recorder_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    store_ = std::make_unique<store::Store>(dir_ / "test.db");
  }
  void TearDown() override {
    store_.reset();
    fs::remove_all(dir_);
  }
  std::string create_run(int n_cols) {
    store::RunRecord r;
    r.id = store::new_run_id();
    for (int i = 0; i < n_cols; ++i) r.columns.push_back(i == 0 ? "t" : "c" + std::to_string(i));
    store_->writer().create_run(r);
    return r.id;
  }
  static std::vector<double> rows(int first, int count, int n_cols) {
    std::vector<double> v;
    for (int r = first; r < first + count; ++r)
      for (int c = 0; c < n_cols; ++c) v.push_back(r * 0.01 + c * 1e-9);
    return v;
  }
  /// Rows per stored chunk, in seq order.
  std::vector<std::int64_t> chunk_sizes(const std::string& id) {
    return store_->readers().with([&](store::RunRepository& repo) {
      std::vector<std::int64_t> out;
      auto s = repo.database().prepare("SELECT n_rows FROM telemetry_chunks WHERE run_id = ?1 ORDER BY seq");
      s.bind(1, id);
      while (s.step()) out.push_back(s.column_int(0));
      return out;
    });
  }
  fs::path dir_;
  std::unique_ptr<store::Store> store_;
};

TEST_F(RunRecorderTest, RowsEventsAndTheEndAreStoredWhole) {
  constexpr int kCols = 4;
  const std::string id = create_run(kCols);
  RunRecorder rec(store_->writer(),
                  {.rows_per_chunk = 10, .progress_interval = std::chrono::milliseconds(0)});
  rec.on_started(id);
  for (int i = 0; i < 7; ++i) rec.on_rows(id, rows(i * 3, 3, kCols), kCols);  // 21 rows
  rec.on_event(id, {0.05, "gust", "0.5 m/s^2 for 1 s"});
  rec.on_progress(id, 0.5, 0.1);
  sim::Metrics m;
  m.steps = 25;
  rec.on_finished(id, engine::RunEnd{RunStatus::completed, "", m, 0.25}, rows(21, 4, kCols), kCols);
  store_->writer().flush();
  auto [run, chunk, events] = store_->readers().with([&](store::RunRepository& repo) {
    return std::make_tuple(repo.get_run(id), repo.read_telemetry(id), repo.events(id));
  });
  ASSERT_TRUE(run);
  EXPECT_EQ(run->status, RunStatus::completed);
  EXPECT_EQ(run->progress, 1.0);
  ASSERT_TRUE(run->metrics);
  EXPECT_EQ((*run->metrics)["steps"], 25);
  EXPECT_EQ(run->telemetry_rows, 25);
  EXPECT_EQ(chunk.data, rows(0, 25, kCols));  // bit-exact, in order
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, "gust");
  EXPECT_EQ(events[0].detail["detail"], "0.5 m/s^2 for 1 s");
}

TEST_F(RunRecorderTest, NoStoredChunkIsLargerThanRowsPerChunk) {
  // The engine hands over a quarter second of rows at once, which at 500x real time is 125 000
  // rows: a download reads a chunk at a time, so the recorder must cut them.
  constexpr int kCols = 3;
  const std::string id = create_run(kCols);
  RunRecorder rec(store_->writer(), {.rows_per_chunk = 100});
  rec.on_started(id);
  rec.on_rows(id, rows(0, 1234, kCols), kCols);
  rec.on_rows(id, rows(1234, 7, kCols), kCols);
  rec.on_finished(id, engine::RunEnd{RunStatus::completed, "", std::nullopt, 1.0}, rows(1241, 555, kCols),
                  kCols);
  store_->writer().flush();
  const auto sizes = chunk_sizes(id);
  std::int64_t total = 0;
  for (auto n : sizes) {
    EXPECT_LE(n, 100);
    total += n;
  }
  EXPECT_EQ(total, 1796);
  const auto all =
      store_->readers().with([&](store::RunRepository& repo) { return repo.read_telemetry(id); });
  EXPECT_EQ(all.data, rows(0, 1796, kCols));
}

TEST_F(RunRecorderTest, TheEndsStatusReasonAndTimeAreStored) {
  const std::string id = create_run(2);
  RunRecorder rec(store_->writer());
  rec.on_started(id);
  rec.on_finished(id, engine::RunEnd{RunStatus::diverged, "|z| > 1000", std::nullopt, 3.5}, {}, 2);
  store_->writer().flush();
  auto run = store_->readers().with([&](store::RunRepository& repo) { return repo.get_run(id); });
  ASSERT_TRUE(run);
  EXPECT_EQ(run->status, RunStatus::diverged);
  EXPECT_EQ(run->error, "|z| > 1000");
  EXPECT_FALSE(run->metrics);
  EXPECT_EQ(run->sim_time, 3.5);
}

TEST_F(RunRecorderTest, WhenSettledWaitsForTheFinishToCommit) {
  const std::string id = create_run(2);
  RunRecorder rec(store_->writer());
  // Not finishing: at once, on this thread.
  bool now = false;
  EXPECT_FALSE(rec.when_settled(id, [&] { now = true; }));
  EXPECT_TRUE(now);
  // Hold the writer so that the finish cannot commit yet.
  std::atomic<bool> release{false};
  store_->writer().post([&](store::RunRepository&) {
    while (!release) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  });
  rec.on_started(id);
  rec.on_finished(id, engine::RunEnd{RunStatus::completed, "", std::nullopt, 1.0}, {}, 2);
  std::atomic<int> seen_status{-1};
  const bool waited = rec.when_settled(id, [&] {
    auto st = store_->readers().with([&](store::RunRepository& repo) { return repo.get_status(id); });
    seen_status = st ? static_cast<int>(*st) : -2;
  });
  EXPECT_TRUE(waited);
  EXPECT_EQ(seen_status, -1);  // not called while the finish waits
  release = true;
  store_->writer().flush();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (seen_status == -1 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  // Called after the commit: a reader sees the final status.
  EXPECT_EQ(seen_status, static_cast<int>(RunStatus::completed));
}

}  // namespace
}  // namespace octosim::service
