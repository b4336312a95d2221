#include "engine/run_manager.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "config/run_config_json.hpp"
#include "engine/command_json.hpp"
#include "engine/internals.hpp"
#include "engine/run_report.hpp"
#include "unit/engine/engine_test_util.hpp"

namespace octosim::engine {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;
using testing::parse;
using testing::TestEncoder;
using testing::wait_until;

/// Records what the engine reports, per run.
struct Recorder final : RunObserver {
  struct Run {
    bool started = false;
    std::vector<double> rows;
    int n_cols = 0;
    std::vector<FlightEvent> events;
    std::optional<RunStatus> final_status;
    std::string reason;
    std::optional<sim::Metrics> metrics;
  };
  std::mutex mu;
  std::condition_variable cv;
  std::map<std::string, Run> runs;
  bool hold_starts = false;  // on_started waits (holding its worker) until release_starts()

  void on_started(const std::string& id) override {
    std::unique_lock l(mu);
    runs[id].started = true;
    cv.notify_all();
    cv.wait(l, [&] { return !hold_starts; });
  }
  void release_starts() {
    std::lock_guard l(mu);
    hold_starts = false;
    cv.notify_all();
  }
  bool wait_started(const std::string& id, std::chrono::seconds timeout = 30s) {
    std::unique_lock l(mu);
    return cv.wait_for(l, timeout, [&] { return runs[id].started; });
  }
  void on_rows(const std::string& id, std::vector<double> rows, int n_cols) override {
    std::lock_guard l(mu);
    runs[id].rows.insert(runs[id].rows.end(), rows.begin(), rows.end());
    runs[id].n_cols = n_cols;
  }
  void on_event(const std::string& id, const FlightEvent& e) override {
    std::lock_guard l(mu);
    runs[id].events.push_back(e);
  }
  void on_progress(const std::string&, double, double) override {}
  void on_finished(const std::string& id, const RunEnd& end, std::vector<double> final_rows,
                   int n_cols) override {
    std::lock_guard l(mu);
    Run& r = runs[id];
    r.rows.insert(r.rows.end(), final_rows.begin(), final_rows.end());
    if (n_cols) r.n_cols = n_cols;
    r.final_status = end.status;
    r.reason = end.reason;
    r.metrics = end.metrics;
    cv.notify_all();
  }
  bool wait_finished(const std::string& id, std::chrono::seconds timeout = 60s) {
    std::unique_lock l(mu);
    return cv.wait_for(l, timeout, [&] { return runs[id].final_status.has_value(); });
  }
};

struct Viewer final : StreamSubscriber {
  std::mutex mu;
  std::vector<json> messages;
  void deliver(StreamMessage m) override {
    std::lock_guard l(mu);
    messages.push_back(json::parse(*m.text));
    EXPECT_EQ(m.droppable(), messages.back()["type"] == "frame" || messages.back()["type"] == "internals");
  }
  std::vector<json> copy() {
    std::lock_guard l(mu);
    return messages;
  }
  bool ended() {
    std::lock_guard l(mu);
    return !messages.empty() && messages.back()["type"] == "end";
  }
};

/// One worker whose budget fits one paced run at a time: a run of unmeasured kind is taken to
/// cost a whole core at pace 1 (the prior), over a budget of half a core.
EngineOptions one_paced_at_a_time(int max_queued) {
  return {.workers = 1, .cpu_budget = 0.5, .run_cost = 1.0, .max_queued = max_queued};
}

struct CsvRows final : TelemetrySink {
  std::vector<double> flat;
  void row(const TelemetryRow& r) override { flat.insert(flat.end(), r.v.begin(), r.v.begin() + r.size); }
};

TEST(RunManagerTest, ConcurrentRunsGiveTheSameTelemetryAsSequentialOnes) {
  Recorder rec;
  TestEncoder encoder;
  RunManager mgr({.workers = 2}, encoder, &rec);
  std::vector<config::RunConfig> configs;
  for (int i = 0; i < 8; ++i)
    configs.push_back(parse(json{{"scenario", i % 2 ? "hover" : "paper_nominal"},
                                 {"controller", {{"type", i % 4 < 2 ? "pid" : "smc"}}},
                                 {"duration", 6.0 + i},
                                 {"seed", i},
                                 {"record_every", 3},
                                 {"sensors", {{"noise_std", {{"z", 0.001}}}}}}));
  for (int i = 0; i < 8; ++i)
    ASSERT_EQ(mgr.submit("r" + std::to_string(i), configs[i]), SubmitResult::accepted);
  for (int i = 0; i < 8; ++i) {
    const std::string id = "r" + std::to_string(i);
    ASSERT_TRUE(rec.wait_finished(id));
    CsvRows alone;
    const HeadlessResult ref = run_headless(configs[i], &alone);
    std::lock_guard l(rec.mu);
    const auto& got = rec.runs[id];
    EXPECT_TRUE(got.started);
    EXPECT_EQ(*got.final_status, RunStatus::completed);
    ASSERT_EQ(got.rows.size(), alone.flat.size()) << id;
    EXPECT_TRUE(std::equal(got.rows.begin(), got.rows.end(), alone.flat.begin(), [](double a, double b) {
      return std::memcmp(&a, &b, sizeof a) == 0;
    })) << id;
    ASSERT_TRUE(got.metrics) << id;
    json m = metrics_to_json(*got.metrics), r = metrics_to_json(ref.metrics);
    for (const char* wall : {"wall_time_s", "compute_time_s", "cpu_time_s", "realtime_factor"})
      m.erase(wall), r.erase(wall);
    EXPECT_EQ(m, r) << id;
  }
}

TEST(RunManagerTest, ViewerGetsHelloFramesEventsAndEnd) {
  Recorder rec;
  TestEncoder encoder;
  RunManager mgr({.workers = 2}, encoder, &rec);
  config::RunConfig c = parse(json{{"scenario", "hover"},
                                   {"controller", {{"type", "pid"}}},
                                   {"duration", 3.0},
                                   {"pace", 4.0},
                                   {"faults", {{{"t", 0.5}, {"rotor", 2}}}}});
  ASSERT_EQ(mgr.submit("v", c), SubmitResult::accepted);
  auto viewer = std::make_shared<Viewer>();
  ASSERT_TRUE(mgr.subscribe("v", viewer));
  const auto start = std::chrono::steady_clock::now();
  ASSERT_TRUE(rec.wait_finished("v"));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_GT(wall, 0.6);  // 3 s at 4× real time is 0.75 s: it was paced, not run flat out
  ASSERT_TRUE(wait_until([&] { return viewer->ended(); }));
  const auto msgs = viewer->copy();
  ASSERT_GE(msgs.size(), 3u);
  EXPECT_EQ(msgs.front()["type"], "hello");
  EXPECT_EQ(msgs.front()["columns"].size(), static_cast<std::size_t>(kBaseColumns + kCommandedColumns));
  EXPECT_EQ(msgs.back()["type"], "end");
  EXPECT_EQ(msgs.back()["status"], "completed");
  int frames = 0, events = 0;
  double last_t = -1;
  for (const auto& m : msgs) {
    if (m["type"] == "frame") {
      ++frames;
      for (const auto& row : m["rows"]) {
        EXPECT_GT(row[0].get<double>(), last_t);  // rows arrive in order, none twice
        last_t = row[0];
      }
    }
    if (m["type"] == "event") {
      ++events;
      EXPECT_EQ(m["kind"], "fault");
    }
  }
  EXPECT_GT(frames, 5);
  EXPECT_EQ(events, 1);
  EXPECT_EQ(encoder.ends.load(), 1);  // one end, serialized once
}

TEST(RunManagerTest, APacedRunsWallTimeIsItsWallClockAndItsSteppingIsTimedApart) {
  Recorder rec;
  TestEncoder encoder;
  RunManager mgr({.workers = 1}, encoder, &rec);
  const config::RunConfig c =
      parse(json{{"scenario", "hover"}, {"controller", {{"type", "pid"}}}, {"duration", 2.0}, {"pace", 4.0}});
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(mgr.submit("p", c), SubmitResult::accepted);
  ASSERT_TRUE(rec.wait_finished("p"));
  const double outside = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::lock_guard l(rec.mu);
  ASSERT_TRUE(rec.runs["p"].metrics);
  const sim::Metrics& m = *rec.runs["p"].metrics;
  // 2 s at 4x real time take 0.5 s of wall clock, nearly all of it asleep between steps.
  EXPECT_GE(m.wall_time_s, 0.45);
  EXPECT_LE(m.wall_time_s, outside);
  EXPECT_GT(m.compute_time_s, 0.0);
  EXPECT_LT(m.compute_time_s, 0.5 * m.wall_time_s);
  EXPECT_GT(m.cpu_time_s, 0.0);
  EXPECT_DOUBLE_EQ(m.realtime_factor, 2.0 / m.wall_time_s);
  EXPECT_LE(m.realtime_factor, 4.4);
}

TEST(RunManagerTest, InternalsGoOnlyToTheViewersWhoAskAtRecordedStepsAtMostTenHz) {
  Recorder rec;
  TestEncoder encoder;
  RunManager mgr({.workers = 2}, encoder, &rec);
  const config::RunConfig c =
      parse(json{{"scenario", "hover"}, {"duration", 3.0}, {"pace", 2.0}, {"record_every", 10}});
  ASSERT_EQ(mgr.submit("i", c), SubmitResult::accepted);
  auto asks = std::make_shared<Viewer>();
  auto quiet = std::make_shared<Viewer>();
  ASSERT_TRUE(mgr.subscribe("i", asks));
  ASSERT_TRUE(mgr.subscribe("i", quiet));
  ASSERT_TRUE(mgr.set_internals("i", asks.get(), control::Axis::z));
  const auto start = std::chrono::steady_clock::now();
  ASSERT_TRUE(rec.wait_finished("i"));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(wait_until([&] { return asks->ended() && quiet->ended(); }));
  int got = 0;
  for (const auto& m : asks->copy()) {
    if (m["type"] != "internals") continue;
    ++got;
    EXPECT_EQ(m["axis"], "z");
    const long long step = m["step"];
    EXPECT_EQ(step % 10, 0) << "not a recorded step";
    EXPECT_EQ(m["t"].get<double>(), static_cast<double>(step) * c.dt_control);
    if (got <= 3) {  // the re-flight to that step shows the same control
      const Reflight r = fly_to_step(c, step, control::Axis::z);
      ASSERT_TRUE(r.has_snapshot);
      EXPECT_EQ(m["u"].get<double>(), r.snapshot.in.u);
    }
  }
  EXPECT_GE(got, 5);
  EXPECT_LE(got, static_cast<int>(wall * 10.0) + 2);  // at most 10 Hz of wall-clock time
  for (const auto& m : quiet->copy()) EXPECT_NE(m["type"], "internals");
  EXPECT_EQ(encoder.internals_sent.load(), got);
  // No longer live once the engine has let the run go (just after its end reached the viewers).
  ASSERT_TRUE(wait_until([&] { return !mgr.snapshot("i"); }));
  EXPECT_FALSE(mgr.set_internals("i", asks.get(), std::nullopt));
}

TEST(RunManagerTest, AFinishedRunLeavesTheEngineOnceItsEndIsDelivered) {
  Recorder rec;
  rec.hold_starts = true;  // the run cannot finish before the viewer is there
  TestEncoder encoder;
  RunManager mgr({.workers = 1}, encoder, &rec);
  ASSERT_EQ(
      mgr.submit("f",
                 parse(json{{"scenario", "hover"}, {"controller", {{"type", "pid"}}}, {"duration", 1.0}})),
      SubmitResult::accepted);
  auto viewer = std::make_shared<Viewer>();
  ASSERT_TRUE(mgr.subscribe("f", viewer));
  rec.release_starts();
  ASSERT_TRUE(rec.wait_finished("f"));
  // No linger: the engine keeps nothing of a finished run (the store serves it from now on).
  ASSERT_TRUE(wait_until([&] { return !mgr.snapshot("f"); }));
  EXPECT_TRUE(viewer->ended());
  EXPECT_FALSE(mgr.subscribe("f", std::make_shared<Viewer>()));
  EXPECT_FALSE(mgr.cancel("f"));
  EXPECT_TRUE(mgr.live_ids().empty());
  EXPECT_EQ(mgr.stats().viewers, 0);
  EXPECT_EQ(mgr.stats().active, 0);
}

TEST(RunManagerTest, CommandsAreAppliedAndAcknowledgedWithTheirSimulationTime) {
  Recorder rec;
  TestEncoder encoder;
  RunManager mgr({.workers = 2}, encoder, &rec);
  ASSERT_EQ(mgr.submit("c", parse(json{{"scenario", "hover"},
                                       {"controller", {{"type", "pid"}}},
                                       {"pace", 2.0},
                                       {"duration", 4.0},
                                       {"record_every", 1}})),
            SubmitResult::accepted);
  ASSERT_TRUE(wait_until([&] {
    const auto s = mgr.snapshot("c");
    return s && s->sim_time > 0.1;
  }));
  std::mutex mu;
  std::vector<CommandReply> replies;
  auto send = [&](const json& msg) {
    const CommandParse p = parse_command(msg, true);
    ASSERT_TRUE(p.command.has_value()) << p.errors[0].message();
    ASSERT_TRUE(mgr.command("c", *p.command, [&](const CommandReply& r) {
      std::lock_guard l(mu);
      replies.push_back(r);
    }));
  };
  send({{"type", "command"}, {"id", "g1"}, {"command", "gust"}, {"accel", {0.5, 0, 0}}, {"duration", 0.5}});
  send({{"type", "command"}, {"id", "p1"}, {"command", "pause"}});
  ASSERT_TRUE(wait_until([&] {
    std::lock_guard l(mu);
    return replies.size() == 2;
  }));
  const auto paused = mgr.snapshot("c");
  ASSERT_TRUE(paused);
  EXPECT_EQ(paused->status, RunStatus::running);
  EXPECT_TRUE(paused->paused);
  {
    std::lock_guard l(mu);
    EXPECT_EQ(paused->sim_time, replies[1].t);  // it stopped where the pause took effect
  }
  // Time stands still while paused: nothing to wait for, so watch it for a while.
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(mgr.snapshot("c")->sim_time, paused->sim_time);
  send({{"type", "command"}, {"id", "f1"}, {"command", "fault"}, {"rotor", 3}, {"effectiveness", 0.0}});
  send({{"type", "command"}, {"id", "r1"}, {"command", "resume"}});
  send({{"type", "command"}, {"id", "x1"}, {"command", "pace"}, {"value", 0}});
  ASSERT_TRUE(rec.wait_finished("c"));
  std::lock_guard l(mu);
  ASSERT_EQ(replies.size(), 5u);
  for (const auto& r : replies) EXPECT_TRUE(r.ok) << r.id << ": " << r.detail;
  EXPECT_EQ(replies[0].id, "g1");
  EXPECT_EQ(replies[0].command, "gust");
  EXPECT_GT(replies[0].t, 0.1);
  std::lock_guard rl(rec.mu);
  const auto& ev = rec.runs["c"].events;
  std::vector<std::string> kinds;
  for (const auto& e : ev) kinds.push_back(e.kind);
  EXPECT_EQ(kinds, (std::vector<std::string>{"gust", "pause", "fault", "resume", "pace"}));
  EXPECT_EQ(*rec.runs["c"].final_status, RunStatus::completed);
  // Every recorded row reaches the observer exactly once, in time order, commands or not.
  const auto& rows = rec.runs["c"].rows;
  const int nc = rec.runs["c"].n_cols;
  ASSERT_GT(nc, 0);
  EXPECT_EQ(rows.size() / nc, 4000u);
  for (std::size_t r = 1; r < rows.size() / nc; ++r)
    ASSERT_GT(rows[r * nc], rows[(r - 1) * nc]) << "row " << r;
}

TEST(RunManagerTest, CancelStopsARunWithinMilliseconds) {
  Recorder rec;
  TestEncoder encoder;
  RunManager mgr({.workers = 1}, encoder, &rec);
  ASSERT_EQ(
      mgr.submit("k",
                 parse(json{{"scenario", "paper"}, {"controller", {{"type", "pid"}}}, {"duration", 3600}})),
      SubmitResult::accepted);
  ASSERT_TRUE(wait_until([&] {
    const auto s = mgr.snapshot("k");
    return s && s->sim_time > 0;
  }));
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(mgr.cancel("k"));
  ASSERT_TRUE(rec.wait_finished("k", 5s));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 1s);
  EXPECT_EQ(*rec.runs["k"].final_status, RunStatus::cancelled);
  EXPECT_FALSE(mgr.cancel("k"));
}

TEST(RunManagerTest, QueueBoundsAndShutdownInterrupts) {
  Recorder rec;
  TestEncoder encoder;
  RunManager mgr(one_paced_at_a_time(2), encoder, &rec);
  const config::RunConfig slow =
      parse(json{{"scenario", "hover"}, {"controller", {{"type", "pid"}}}, {"pace", 1.0}});
  EXPECT_EQ(mgr.submit("a", slow), SubmitResult::accepted);
  EXPECT_EQ(mgr.submit("a", slow), SubmitResult::duplicate);
  EXPECT_EQ(mgr.submit("b", slow), SubmitResult::accepted);
  EXPECT_EQ(mgr.submit("c", slow), SubmitResult::accepted);
  EXPECT_FALSE(mgr.can_accept());
  EXPECT_FALSE(mgr.can_accept(slow));
  EXPECT_EQ(mgr.submit("d", slow), SubmitResult::queue_full);
  // The queue is full, but a pace-0 run would start in the free batch slot.
  EXPECT_TRUE(mgr.can_accept(parse(json{{"scenario", "hover"}, {"controller", {{"type", "pid"}}}})));
  ASSERT_TRUE(rec.wait_started("a"));
  EXPECT_EQ(mgr.snapshot("b")->status, RunStatus::queued);
  EXPECT_EQ(mgr.stats().queued, 2);
  EXPECT_TRUE(mgr.cancel("b"));  // a queued run can be cancelled
  ASSERT_TRUE(rec.wait_finished("b", 5s));
  mgr.shutdown();
  std::lock_guard l(rec.mu);
  EXPECT_EQ(*rec.runs["a"].final_status, RunStatus::interrupted);
  EXPECT_EQ(*rec.runs["b"].final_status, RunStatus::cancelled);
  EXPECT_EQ(*rec.runs["c"].final_status, RunStatus::interrupted);
  EXPECT_FALSE(rec.runs["b"].started);
  EXPECT_FALSE(rec.runs["c"].started);
  EXPECT_FALSE(rec.runs["c"].metrics);  // it never had a Simulation
}

// Defect 1 (issue 10): cancelling a queued run took a slot (`++active`) for finish() to give
// back. With its only worker held, the engine shows the slot accounting before any finish runs.
TEST(RunManagerTest, CancellingAQueuedRunTakesNoSlot) {
  Recorder rec;
  rec.hold_starts = true;
  TestEncoder encoder;
  RunManager mgr(one_paced_at_a_time(2), encoder, &rec);
  const config::RunConfig slow =
      parse(json{{"scenario", "hover"}, {"controller", {{"type", "pid"}}}, {"pace", 1.0}});
  ASSERT_EQ(mgr.submit("a", slow), SubmitResult::accepted);
  ASSERT_EQ(mgr.submit("b", slow), SubmitResult::accepted);
  ASSERT_TRUE(rec.wait_started("a"));  // the only worker is now inside a's on_started
  ASSERT_TRUE(mgr.cancel("b"));
  const EngineStats s = mgr.stats();
  EXPECT_EQ(s.active, 1);  // a alone holds a slot
  EXPECT_EQ(s.queued, 0);
  rec.release_starts();
  ASSERT_TRUE(rec.wait_finished("b", 5s));
  EXPECT_EQ(mgr.stats().active, 1);
  std::lock_guard l(rec.mu);
  EXPECT_EQ(*rec.runs["b"].final_status, RunStatus::cancelled);
  EXPECT_FALSE(rec.runs["b"].started);
}

// Defect 2 (issue 10): shutdown() finished the queued runs as if they held a slot, so the
// count of active runs went below zero.
TEST(RunManagerTest, ShutdownReleasesOnlyTheSlotsThatWereHeld) {
  Recorder rec;
  TestEncoder encoder;
  RunManager mgr(one_paced_at_a_time(4), encoder, &rec);
  const config::RunConfig slow =
      parse(json{{"scenario", "hover"}, {"controller", {{"type", "pid"}}}, {"pace", 1.0}});
  for (const char* id : {"a", "b", "c", "d"}) ASSERT_EQ(mgr.submit(id, slow), SubmitResult::accepted);
  ASSERT_TRUE(rec.wait_started("a"));
  EXPECT_EQ(mgr.stats().active, 1);
  EXPECT_EQ(mgr.stats().queued, 3);
  mgr.shutdown();
  const EngineStats s = mgr.stats();
  EXPECT_EQ(s.active, 0);
  EXPECT_EQ(s.queued, 0);
  std::lock_guard l(rec.mu);
  for (const char* id : {"a", "b", "c", "d"})
    EXPECT_EQ(*rec.runs[id].final_status, RunStatus::interrupted) << id;
  EXPECT_FALSE(mgr.can_accept());
}

// Defect 3 (issue 10): the snapshot showed the config's pace, not the one in force.
TEST(RunManagerTest, SnapshotShowsThePaceInForce) {
  Recorder rec;
  TestEncoder encoder;
  RunManager mgr({.workers = 1}, encoder, &rec);
  ASSERT_EQ(
      mgr.submit("p", parse(json{{"scenario", "hover"}, {"controller", {{"type", "pid"}}}, {"pace", 1.0}})),
      SubmitResult::accepted);
  ASSERT_TRUE(rec.wait_started("p"));
  EXPECT_EQ(mgr.snapshot("p")->pace, 1.0);
  std::atomic<bool> acked{false};
  ASSERT_TRUE(mgr.command("p", Command{"x", PaceCommand{3.0}}, [&](const CommandReply& r) { acked = r.ok; }));
  ASSERT_TRUE(wait_until([&] { return acked.load(); }));
  EXPECT_EQ(mgr.snapshot("p")->pace, 3.0);
}

TEST(RunManagerTest, AQueuedRunStartsWhenASlotIsFreed) {
  Recorder rec;
  TestEncoder encoder;
  RunManager mgr({.workers = 1, .max_queued = 8}, encoder, &rec);
  const config::RunConfig quick =
      parse(json{{"scenario", "hover"}, {"controller", {{"type", "pid"}}}, {"duration", 0.5}});
  for (const char* id : {"a", "b", "c"}) ASSERT_EQ(mgr.submit(id, quick), SubmitResult::accepted);
  for (const char* id : {"a", "b", "c"}) {
    ASSERT_TRUE(rec.wait_finished(id));
    std::lock_guard l(rec.mu);
    EXPECT_EQ(*rec.runs[id].final_status, RunStatus::completed) << id;
  }
  ASSERT_TRUE(wait_until([&] { return mgr.stats().active == 0; }));
  EXPECT_EQ(mgr.stats().queued, 0);
}

TEST(CommandJsonTest, ParsesEveryCommandAndNamesBadFields) {
  EXPECT_TRUE(parse_command(json{{"command", "pause"}}, false).command.has_value());
  EXPECT_FALSE(parse_command(json{{"command", "pause"}}, true).command.has_value());
  const auto fault = parse_command(
      json{{"type", "command"}, {"command", "fault"}, {"rotor", 9}, {"effectiveness", 0}}, true);
  ASSERT_EQ(fault.errors.size(), 1u);
  EXPECT_EQ(fault.errors[0].message(), "/rotor: must be in [1, 8], got 9");
  const auto gust = parse_command(json{{"command", "gust"}, {"accel", {1, 2}}, {"duration", 1}}, false);
  ASSERT_EQ(gust.errors.size(), 1u);
  EXPECT_EQ(gust.errors[0].pointer, "/accel");
  const auto extra = parse_command(json{{"command", "mass"}, {"scale", 1.2}, {"sclae", 1}}, false);
  ASSERT_EQ(extra.errors.size(), 1u);
  EXPECT_EQ(extra.errors[0].message(), "/sclae: unknown field");
  const auto sp =
      parse_command(json{{"command", "setpoint"}, {"x", 1}, {"y", 2}, {"z", 3}, {"id", "s"}}, false);
  ASSERT_TRUE(sp.command.has_value());
  EXPECT_EQ(sp.command->id, "s");
  EXPECT_EQ(std::get<SetpointCommand>(sp.command->body).blend, 2.0);
  EXPECT_EQ(parse_command(json{{"command", "jump"}}, false).errors[0].pointer, "/command");
}

}  // namespace
}  // namespace octosim::engine
