#include "sweep/sweep_runner.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <boost/asio/post.hpp>
#include <boost/asio/thread_pool.hpp>
#include <sstream>

#include "store/database.hpp"
#include "sweep/sweep_merge.hpp"
#include "sweep/sweep_report.hpp"
#include "unit/store/store_test_util.hpp"
#include "unit/sweep/sweep_test_util.hpp"

namespace octosim::sweep {
namespace {

using nlohmann::json;
using store::testing::TempDir;
using testing::Flown;
using testing::fly;
using testing::kMerge;
using testing::plan_of;
using testing::small_spec;

std::string csv_of(const std::filesystem::path& path) {
  store::Database db = store::Database::open_reader(path);
  SweepRepository repo(db);
  const auto sweeps = repo.list_sweeps();
  const SweepRecord* chosen = &sweeps.front();
  for (const auto& s : sweeps)
    if (s.shard_count == 1) chosen = &s;
  std::ostringstream out;
  write_csv(repo, *chosen, stored_plan(*chosen), out);
  return out.str();
}

TEST(SweepRunnerTest, FliesEveryFlightAndRecordsIt) {
  TempDir dir;
  const SweepPlan plan = plan_of(small_spec());
  RunnerOptions o;
  o.workers = 2;
  int calls = 0;
  o.progress = [&](const SweepProgress&) { ++calls; };
  const Flown f = fly(dir / "sweep.db", plan, o);
  EXPECT_EQ(f.summary.status, RunStatus::completed);
  EXPECT_EQ(f.summary.progress.flights_total, 24);
  EXPECT_EQ(f.summary.progress.flights_done, 24);
  EXPECT_EQ(f.summary.progress.cases_done, 12);
  EXPECT_EQ(f.summary.progress.completed, 24);
  EXPECT_GE(calls, 1);

  store::Database db = store::Database::open_reader(dir / "sweep.db");
  SweepRepository repo(db);
  const auto sweep = repo.get_sweep(f.sweep_id);
  ASSERT_TRUE(sweep);
  EXPECT_EQ(sweep->status, RunStatus::completed);
  EXPECT_EQ(sweep->flights_recorded, 24);
  EXPECT_EQ(sweep->n_cases, 12);
  EXPECT_TRUE(sweep->finished_at.has_value());
  EXPECT_EQ(sweep->git_commit, "abc");
  const auto flight = repo.get_flight(f.sweep_id, 7, 1, plan.spec().metrics);
  ASSERT_TRUE(flight);
  EXPECT_EQ(flight->params, plan.params(7));
  EXPECT_FALSE(flight->run_id.has_value());  // telemetry "none"
  ASSERT_EQ(flight->metrics.size(), 4u);
  EXPECT_TRUE(flight->metrics[0].has_value());
  EXPECT_FALSE(flight->metrics[3].has_value());  // no x step in a hover: undefined
  // Its config is an ordinary run config: flown again, it gives the same metrics.
  const config::ParseResult again = config::parse_run_config(flight->config);
  ASSERT_TRUE(again.ok());
  const auto direct = fly_flight(plan, 7, 1);
  ASSERT_TRUE(direct);
  EXPECT_EQ(direct->record.metrics, flight->metrics);
  // Paging sorted by a metric.
  FlightQuery q;
  q.sort_metric = 2;  // effort
  q.descending = true;
  q.limit = 5;
  const FlightPage page = repo.page_flights(f.sweep_id, plan.spec().metrics, q);
  EXPECT_EQ(page.total, 24);
  ASSERT_EQ(page.flights.size(), 5u);
  for (std::size_t i = 1; i < page.flights.size(); ++i)
    EXPECT_GE(*page.flights[i - 1].metrics[2], *page.flights[i].metrics[2]);
}

TEST(SweepRunnerTest, ResultsDoNotDependOnWorkersShardsOrOrder) {
  TempDir dir;
  const SweepPlan plan = plan_of(small_spec());
  RunnerOptions one;
  one.workers = 1;
  fly(dir / "one.db", plan, one);
  RunnerOptions three;
  three.workers = 3;
  fly(dir / "three.db", plan, three);
  const std::string whole = csv_of(dir / "one.db");
  EXPECT_EQ(whole, csv_of(dir / "three.db"));
  EXPECT_EQ(std::count(whole.begin(), whole.end(), '\n'), 25);  // header + 24 flights

  // Three shards, merged (in another order), give the same bytes.
  std::vector<std::filesystem::path> shards;
  for (int i : {2, 0, 1}) {
    RunnerOptions o;
    o.workers = 2;
    o.shard = {i, 3};
    const auto path = dir / ("shard-" + std::to_string(i) + "-of-3.db");
    const Flown f = fly(path, plan, o);
    EXPECT_EQ(f.summary.progress.flights_total, 8);
    shards.push_back(path);
  }
  {
    store::Database out = store::Database::open(dir / "merged.db", store::source_migrations_dir());
    const MergeResult m = merge_sweeps(out, shards, kMerge);
    EXPECT_EQ(m.flights_added, 24);
    EXPECT_TRUE(m.missing_cases.empty());
    EXPECT_EQ(m.spec_hash, plan.hash());
    // Merging again, and with an overlapping whole sweep, changes nothing.
    const MergeResult again = merge_sweeps(out, {shards[0], dir / "one.db", shards[1]}, kMerge);
    EXPECT_EQ(again.flights_added, 0);
    EXPECT_EQ(again.flights_recorded, 24);
    EXPECT_EQ(SweepRepository(out).get_sweep(m.sweep_id)->status, RunStatus::completed);
  }
  EXPECT_EQ(csv_of(dir / "merged.db"), whole);
}

/// Runs each chain posted to it on `pool`, one step per task (as the engine does), counting the
/// steps and the flights landed (yields); refuses chains after `accept` of them.
struct ChainPool {
  boost::asio::thread_pool& pool;
  int accept = 1 << 30;
  int stop_after_steps = 1 << 30;
  std::atomic<int> chains{0}, steps{0}, yields{0};
  using Step = std::function<engine::ChainStep(bool)>;
  void post(std::shared_ptr<Step> step) {
    boost::asio::post(pool, [this, step] {
      const engine::ChainStep next = (*step)(steps.fetch_add(1) >= stop_after_steps);
      if (next == engine::ChainStep::done) return;
      if (next == engine::ChainStep::yield) ++yields;
      post(step);
    });
  }
  PostChain poster() {
    return [this](Step step) {
      if (chains.fetch_add(1) >= accept) return false;
      post(std::make_shared<Step>(std::move(step)));
      return true;
    };
  }
};

TEST(SweepRunnerTest, FlightsFlownInShortStepsOnAPoolGiveTheSameResults) {
  TempDir dir;
  const SweepPlan plan = plan_of(small_spec());
  RunnerOptions threads;
  threads.workers = 2;
  fly(dir / "threads.db", plan, threads);

  // A pool of two threads taking one step per task, as a server's engine does: every flight is
  // cut into many steps, and each chain yields once per landed flight.
  boost::asio::thread_pool pool(2);
  ChainPool chains{pool};
  RunnerOptions posted;
  posted.workers = 2;
  posted.post_chain = chains.poster();
  posted.chunk_budget = std::chrono::microseconds(1);  // 16 control steps a task
  const Flown f = fly(dir / "posted.db", plan, posted);
  pool.join();
  EXPECT_EQ(f.summary.status, RunStatus::completed);
  EXPECT_EQ(f.summary.progress.flights_done, 24);
  EXPECT_EQ(chains.chains.load(), 2);
  EXPECT_EQ(chains.yields.load(), 24);
  EXPECT_GT(chains.steps.load(), 5 * 24);  // 300 control steps a flight: no flight flew in one task
  EXPECT_EQ(csv_of(dir / "posted.db"), csv_of(dir / "threads.db"));
}

TEST(SweepRunnerTest, APoolThatRefusesEndsTheSweepAsFailedNotHung) {
  TempDir dir;
  const SweepPlan plan = plan_of(small_spec());
  boost::asio::thread_pool pool(1);
  ChainPool chains{pool, 0};  // a pool shutting down already
  RunnerOptions o;
  o.workers = 2;
  o.post_chain = chains.poster();
  const Flown f = fly(dir / "refused.db", plan, o);
  pool.join();
  EXPECT_EQ(f.summary.status, RunStatus::failed);
  EXPECT_EQ(f.summary.progress.flights_done, 0);
}

TEST(SweepRunnerTest, AChainToldToStopEndsTheSweepAsFailedNotHung) {
  TempDir dir;
  const SweepPlan plan = plan_of(small_spec());
  boost::asio::thread_pool pool(1);
  ChainPool chains{pool};
  chains.stop_after_steps = 200;  // an engine stopping: each chain is told so at its next step
  RunnerOptions o;
  o.workers = 2;
  o.post_chain = chains.poster();
  o.chunk_budget = std::chrono::microseconds(1);  // 16 control steps a task
  const Flown f = fly(dir / "stopped.db", plan, o);
  pool.join();
  EXPECT_EQ(f.summary.status, RunStatus::failed);
  EXPECT_GT(f.summary.progress.flights_done, 0);
  EXPECT_LT(f.summary.progress.flights_done, 24);
}

TEST(SweepRunnerTest, AMissingShardIsNamedAndADifferentSpecRefused) {
  TempDir dir;
  const SweepPlan plan = plan_of(small_spec());
  RunnerOptions o;
  o.shard = {0, 3};
  fly(dir / "shard-0-of-3.db", plan, o);
  o.shard = {2, 3};
  fly(dir / "shard-2-of-3.db", plan, o);
  store::Database out = store::Database::open(dir / "sweep.db", store::source_migrations_dir());
  const MergeResult m = merge_sweeps(out, sweep_files(dir.path()), kMerge);
  EXPECT_EQ(m.sources.size(), 2u);                                       // sweep.db itself is skipped
  EXPECT_EQ(m.missing_cases, (std::vector<std::int64_t>{1, 4, 7, 10}));  // shard 1 of 3
  EXPECT_EQ(m.shard_counts, std::vector<int>{3});
  EXPECT_EQ(SweepRepository(out).get_sweep(m.sweep_id)->status, RunStatus::interrupted);

  json other = small_spec();
  other["random"]["seed"] = 10;
  const SweepPlan plan2 = plan_of(other);
  o.shard = {1, 3};
  fly(dir / "other.db", plan2, o);
  try {
    merge_sweeps(out, {dir / "shard-0-of-3.db", dir / "other.db"}, kMerge);
    ADD_FAILURE() << "merged different specs";
  } catch (const SpecMismatch& e) {
    EXPECT_NE(std::string(e.what()).find(plan.hash()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(plan2.hash()), std::string::npos) << e.what();
  }
  EXPECT_THROW(merge_sweeps(out, {dir / "other.db"}, kMerge), SpecMismatch);  // the output's spec
  // A server's database holds many sweeps: there, another spec's sweep is merged beside.
  MergeOptions many = kMerge;
  many.single_spec_output = false;
  const MergeResult beside = merge_sweeps(out, {dir / "other.db"}, many);
  EXPECT_EQ(beside.spec_hash, plan2.hash());
  EXPECT_EQ(SweepRepository(out).list_sweeps().size(), 2u);
}

TEST(SweepRunnerTest, ARerunResumesWhatWasNotRecorded) {
  TempDir dir;
  const SweepPlan plan = plan_of(small_spec());
  std::atomic<bool> stop{false};
  RunnerOptions o;
  o.workers = 1;
  o.cancel = &stop;
  o.batch_flights = 1;
  o.progress_interval = std::chrono::milliseconds(1);
  o.progress = [&](const SweepProgress& p) {
    if (p.flights_done >= 5) stop = true;
  };
  const Flown first = fly(dir / "sweep.db", plan, o);
  EXPECT_EQ(first.summary.status, RunStatus::cancelled);
  EXPECT_LT(first.summary.progress.flights_done, 24);
  EXPECT_GE(first.summary.progress.flights_done, 5);

  stop = false;
  o.progress = {};
  const Flown second = fly(dir / "sweep.db", plan, o);
  EXPECT_EQ(second.sweep_id, first.sweep_id);
  EXPECT_EQ(second.summary.status, RunStatus::completed);
  EXPECT_EQ(second.summary.progress.flights_resumed, first.summary.progress.flights_done);
  EXPECT_EQ(second.summary.progress.flights_done, 24);
  EXPECT_EQ(second.summary.progress.completed, 24 - first.summary.progress.flights_done);
  EXPECT_EQ(second.summary.progress.cases_done, 12);
  const Flown third = fly(dir / "sweep.db", plan, o);
  EXPECT_EQ(third.summary.progress.flights_resumed, 24);
  EXPECT_EQ(third.summary.progress.completed, 0);

  TempDir ref;
  fly(ref / "sweep.db", plan, {});
  EXPECT_EQ(csv_of(dir / "sweep.db"), csv_of(ref / "sweep.db"));
}

TEST(SweepRunnerTest, DivergedAndCrashedFlightsAreResults) {
  json doc = small_spec();
  doc.erase("random");
  // Case 1 tips over at once (diverged); controller 1's case-0 MF widths are so small a
  // Gaussian's sigma is 0 (the controller throws: crashed).
  doc["grid"] = {{"/initial_state", json::array({json{{"z", 0}}, json{{"z", 5}, {"phi", 1.45}}})}};
  doc["controllers"] = json::array({"pid", json{{"type", "it2_adaptive"}, {"x", {{"range", {5e-324, 2}}}}}});
  const SweepPlan plan = plan_of(doc);
  TempDir dir;
  const Flown f = fly(dir / "sweep.db", plan, {});
  EXPECT_EQ(f.summary.status, RunStatus::completed);
  EXPECT_EQ(f.summary.progress.diverged, 1);
  EXPECT_EQ(f.summary.progress.crashed, 2);
  store::Database db = store::Database::open_reader(dir / "sweep.db");
  SweepRepository repo(db);
  const auto crashed = repo.get_flight(f.sweep_id, 0, 1, plan.spec().metrics);
  ASSERT_TRUE(crashed);
  EXPECT_EQ(crashed->status, FlightStatus::crashed);
  EXPECT_NE(crashed->error.value_or("").find("sigma"), std::string::npos);
  const auto diverged = repo.get_flight(f.sweep_id, 1, 0, plan.spec().metrics);
  EXPECT_EQ(diverged->status, FlightStatus::diverged);
  EXPECT_NE(diverged->error.value_or("").find("tilt"), std::string::npos);
  EXPECT_FALSE(diverged->success);
}

TEST(SweepRunnerTest, KeptTelemetryIsAnOrdinaryRun) {
  json doc = small_spec();
  doc.erase("random");
  doc["grid"] = {{"/plant/mass", {1.6}}};
  doc["telemetry"] = {{"every", 1}};
  doc["base"]["duration"] = 0.6;  // 600 rows: two chunks
  TempDir dir;
  const SweepPlan plan = plan_of(doc);
  const Flown f = fly(dir / "sweep.db", plan, {});
  store::Database db = store::Database::open_reader(dir / "sweep.db");
  SweepRepository repo(db);
  const auto flight = repo.get_flight(f.sweep_id, 0, 0, plan.spec().metrics);
  ASSERT_TRUE(flight && flight->run_id);
  store::RunRepository runs(db);
  const auto run = runs.get_run(*flight->run_id);
  ASSERT_TRUE(run);
  EXPECT_EQ(run->status, RunStatus::completed);
  EXPECT_EQ(run->telemetry_rows, 600);
  EXPECT_EQ(run->config["record_every"], 1);
  EXPECT_EQ(runs.read_telemetry(run->id).n_rows(), 600u);

  // "failures": only flights that are not a success keep theirs: a diverged one here.
  doc["telemetry"] = "failures";
  doc["controllers"] = {"pid"};
  doc["base"]["initial_state"] = {{"z", 5}, {"phi", 1.45}};
  TempDir dir2;
  const SweepPlan plan2 = plan_of(doc);
  const Flown g = fly(dir2 / "sweep.db", plan2, {});
  store::Database db2 = store::Database::open_reader(dir2 / "sweep.db");
  EXPECT_TRUE(SweepRepository(db2).get_flight(g.sweep_id, 0, 0, plan2.spec().metrics)->run_id.has_value());
  doc["base"].erase("initial_state");  // completed, within 0.1 m: nothing kept
  TempDir dir3;
  const SweepPlan plan3 = plan_of(doc);
  const Flown h = fly(dir3 / "sweep.db", plan3, {});
  store::Database db3 = store::Database::open_reader(dir3 / "sweep.db");
  EXPECT_FALSE(SweepRepository(db3).get_flight(h.sweep_id, 0, 0, plan3.spec().metrics)->run_id.has_value());
  EXPECT_EQ(store::RunRepository(db3).count_runs(), 0);

  // Merged, the kept run comes along, once.
  store::Database out = store::Database::open(dir / "merged.db", store::source_migrations_dir());
  merge_sweeps(out, {dir / "sweep.db"}, kMerge);
  merge_sweeps(out, {dir / "sweep.db"}, kMerge);
  store::RunRepository merged(out);
  EXPECT_EQ(merged.count_runs(), 2);
  EXPECT_EQ(merged.read_telemetry(*flight->run_id).n_rows(), 600u);
  // Deleting the sweep deletes its kept runs.
  SweepRepository mrepo(out);
  EXPECT_TRUE(mrepo.delete_sweep(mrepo.list_sweeps().front().id));
  EXPECT_EQ(merged.count_runs(), 0);
}

TEST(SweepRunnerTest, ShardCases) {
  EXPECT_EQ(shard_cases(10, {0, 3}), 4);
  EXPECT_EQ(shard_cases(10, {1, 3}), 3);
  EXPECT_EQ(shard_cases(10, {2, 3}), 3);
  EXPECT_EQ(shard_cases(2, {2, 3}), 0);
  EXPECT_EQ(shard_cases(10, {0, 1}), 10);
}

}  // namespace
}  // namespace octosim::sweep
