#include "http/run_recorder.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "store/run_id.hpp"
#include "store/store.hpp"

namespace octosim::http {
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
  rec.on_finished(id, engine::LiveStatus::completed, "", nlohmann::json{{"steps", 25}}, rows(21, 4, kCols),
                  kCols, 0.25);
  store_->writer().flush();
  auto [run, chunk, events] = store_->readers().with([&](store::RunRepository& repo) {
    return std::make_tuple(repo.get_run(id), repo.read_telemetry(id), repo.events(id));
  });
  ASSERT_TRUE(run);
  EXPECT_EQ(run->status, store::RunStatus::completed);
  EXPECT_EQ(run->progress, 1.0);
  ASSERT_TRUE(run->metrics);
  EXPECT_EQ((*run->metrics)["steps"], 25);
  EXPECT_EQ(run->telemetry_rows, 25);
  EXPECT_EQ(chunk.data, rows(0, 25, kCols));  // bit-exact, in order
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, "gust");
  EXPECT_EQ(events[0].detail["detail"], "0.5 m/s^2 for 1 s");
}

TEST_F(RunRecorderTest, FinalStatusesMapToTheStore) {
  EXPECT_EQ(to_store_status(engine::LiveStatus::diverged), store::RunStatus::diverged);
  EXPECT_EQ(to_store_status(engine::LiveStatus::paused), store::RunStatus::running);
  EXPECT_EQ(to_store_status(engine::LiveStatus::interrupted), store::RunStatus::interrupted);

  const std::string id = create_run(2);
  RunRecorder rec(store_->writer());
  rec.on_started(id);
  rec.on_finished(id, engine::LiveStatus::diverged, "|z| > 1000", nullptr, {}, 2, 3.5);
  store_->writer().flush();
  auto run = store_->readers().with([&](store::RunRepository& repo) { return repo.get_run(id); });
  ASSERT_TRUE(run);
  EXPECT_EQ(run->status, store::RunStatus::diverged);
  EXPECT_EQ(run->error, "|z| > 1000");
  EXPECT_FALSE(run->metrics);
  EXPECT_EQ(run->sim_time, 3.5);
}

}  // namespace
}  // namespace octosim::http
