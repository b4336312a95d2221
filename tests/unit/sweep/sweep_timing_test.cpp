// A sweep's times (started_at, finished_at: its elapsed time and rate) move only when flights
// are flown or brought: not by a rerun with nothing left, nor by a merge or an import that adds
// no flight (issue 21, finding 7). A merge that refuses leaves nothing behind (finding 14).
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "store/database.hpp"
#include "sweep/sweep_merge.hpp"
#include "sweep/sweep_runner.hpp"
#include "unit/store/store_test_util.hpp"
#include "unit/sweep/sweep_test_util.hpp"

namespace octosim::sweep {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using nlohmann::json;
using store::testing::TempDir;
using testing::fly;
using testing::kMerge;
using testing::plan_of;
using testing::small_spec;

/// The one sweep of a database file (or its whole one, shard 0 of 1).
SweepRecord sweep_in(const fs::path& path) {
  store::Database db = store::Database::open_reader(path);
  const auto sweeps = SweepRepository(db).list_sweeps();
  for (const auto& s : sweeps)
    if (s.shard_count == 1) return s;
  return sweeps.at(0);
}

MergeResult merge(const fs::path& out, const std::vector<fs::path>& in, MergeOptions o = kMerge) {
  store::Database db = store::Database::open(out, store::source_migrations_dir());
  return merge_sweeps(db, in, o);
}

TEST(SweepTimingTest, ARerunWithNothingLeftToFlyKeepsTheTimes) {
  TempDir dir;
  const SweepPlan plan = plan_of(small_spec());
  fly(dir / "sweep.db", plan);
  const SweepRecord first = sweep_in(dir / "sweep.db");
  ASSERT_TRUE(first.started_at && first.finished_at);
  std::this_thread::sleep_for(30ms);
  const auto again = fly(dir / "sweep.db", plan);
  EXPECT_EQ(again.summary.progress.flights_resumed, 24);
  const SweepRecord second = sweep_in(dir / "sweep.db");
  EXPECT_EQ(second.status, RunStatus::completed);
  EXPECT_EQ(second.started_at, first.started_at);
  EXPECT_EQ(second.finished_at, first.finished_at);
}

TEST(SweepTimingTest, AMergeTakesTheSpanOfTheFlightsItBringsAndAnEmptyOneChangesNothing) {
  TempDir dir;
  const SweepPlan plan = plan_of(small_spec());
  RunnerOptions o;
  o.shard = {0, 2};
  fly(dir / "shard-0-of-2.db", plan, o);
  std::this_thread::sleep_for(30ms);
  o.shard = {1, 2};
  fly(dir / "shard-1-of-2.db", plan, o);
  const SweepRecord s0 = sweep_in(dir / "shard-0-of-2.db"), s1 = sweep_in(dir / "shard-1-of-2.db");
  ASSERT_TRUE(s0.started_at && s0.finished_at && s1.started_at && s1.finished_at);

  // The first shard alone: the merged sweep has its times, not the merge's.
  std::this_thread::sleep_for(30ms);
  const fs::path out = dir / "merged.db";
  merge(out, {dir / "shard-0-of-2.db"});
  SweepRecord m = sweep_in(out);
  EXPECT_EQ(m.status, RunStatus::interrupted);
  EXPECT_EQ(m.started_at, s0.started_at);
  EXPECT_EQ(m.finished_at, s0.finished_at);

  // The second brings the rest: from the first start to the last finish.
  merge(out, {dir / "shard-1-of-2.db"});
  m = sweep_in(out);
  EXPECT_EQ(m.status, RunStatus::completed);
  EXPECT_EQ(m.started_at, s0.started_at);
  EXPECT_EQ(m.finished_at, s1.finished_at);

  // Merged again, later: nothing added, nothing moves (the elapsed time stays the flying's).
  std::this_thread::sleep_for(30ms);
  const MergeResult again = merge(out, {dir / "shard-0-of-2.db", dir / "shard-1-of-2.db"});
  EXPECT_EQ(again.flights_added, 0);
  const SweepRecord after = sweep_in(out);
  EXPECT_EQ(after.status, RunStatus::completed);
  EXPECT_EQ(after.started_at, m.started_at);
  EXPECT_EQ(after.finished_at, m.finished_at);
}

TEST(SweepTimingTest, AnImportIntoAStoreThatFlewTheSweepItselfAddsNothingAndMovesNothing) {
  TempDir dir;
  const SweepPlan plan = plan_of(small_spec());
  fly(dir / "server.db", plan);  // a server's own sweep of this spec
  fly(dir / "cli.db", plan);     // the same spec flown elsewhere
  const SweepRecord before = sweep_in(dir / "server.db");
  std::this_thread::sleep_for(30ms);
  MergeOptions many = kMerge;
  many.single_spec_output = false;
  for (int i = 0; i < 2; ++i) {
    const MergeResult r = merge(dir / "server.db", {dir / "cli.db"}, many);
    EXPECT_EQ(r.sweep_id, before.id);
    EXPECT_EQ(r.flights_added, 0);
  }
  const SweepRecord after = sweep_in(dir / "server.db");
  EXPECT_EQ(after.status, before.status);
  EXPECT_EQ(after.started_at, before.started_at);
  EXPECT_EQ(after.finished_at, before.finished_at);
}

TEST(SweepTimingTest, AMergeThatRefusesLeavesNoFileAndNoFolder) {
  TempDir dir;
  const SweepPlan plan = plan_of(small_spec());
  json other = small_spec();
  other["random"]["seed"] = 10;
  RunnerOptions o;
  o.shard = {0, 2};
  fly(dir / "in" / "shard-0-of-2.db", plan, o);
  o.shard = {1, 2};
  fly(dir / "in" / "shard-1-of-2.db", plan_of(other), o);

  const fs::path out = dir / "out" / "deeper" / "sweep.db";
  EXPECT_THROW(merge_into_file(out, sweep_files(dir / "in"), kMerge, store::source_migrations_dir()),
               SpecMismatch);
  EXPECT_FALSE(fs::exists(dir / "out"));
  EXPECT_THROW(
      merge_into_file(dir / "in" / "sweep.db", {dir / "nothing.db"}, kMerge, store::source_migrations_dir()),
      std::exception);
  EXPECT_FALSE(fs::exists(dir / "in" / "sweep.db"));
  EXPECT_EQ(sweep_files(dir / "in").size(), 2u);  // no temporary file left beside the inputs

  // An output that exists is refused before anything is written: it is as it was.
  const MergeResult first = merge_into_file(dir / "in" / "sweep.db", {dir / "in" / "shard-0-of-2.db"}, kMerge,
                                            store::source_migrations_dir());
  EXPECT_EQ(first.flights_added, 12);
  const SweepRecord before = sweep_in(dir / "in" / "sweep.db");
  EXPECT_THROW(merge_into_file(dir / "in" / "sweep.db", {dir / "in" / "shard-1-of-2.db"}, kMerge,
                               store::source_migrations_dir()),
               SpecMismatch);
  const SweepRecord after = sweep_in(dir / "in" / "sweep.db");
  EXPECT_EQ(after.flights_recorded, 12);
  EXPECT_EQ(after.finished_at, before.finished_at);

  // And one that succeeds is there under its name, whole.
  const fs::path fresh = dir / "fresh" / "sweep.db";
  const MergeResult r =
      merge_into_file(fresh, {dir / "in" / "shard-0-of-2.db"}, kMerge, store::source_migrations_dir());
  EXPECT_EQ(r.flights_added, 12);
  EXPECT_EQ(sweep_in(fresh).flights_recorded, 12);
  EXPECT_EQ(sweep_files(dir / "fresh"), std::vector<fs::path>{fresh});
}

}  // namespace
}  // namespace octosim::sweep
