#include "engine/run_report.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "engine/simulation.hpp"
#include "unit/engine/engine_test_util.hpp"

namespace octosim::engine {
namespace {

using nlohmann::json;
using testing::parse;

TEST(RunReportTest, EachTimingFigureHasOneName) {
  sim::Metrics m;
  set_timings(m, 12.0, 4.0, 0.5, 0.25);
  const json j = metrics_to_json(m);
  EXPECT_EQ(j["wall_time_s"], 4.0);
  EXPECT_EQ(j["compute_time_s"], 0.5);
  EXPECT_EQ(j["cpu_time_s"], 0.25);
  EXPECT_EQ(j["realtime_factor"], 3.0);  // simulated time over the wall clock, not the stepping
  int timing_keys = 0;
  for (const auto& [k, v] : j.items())
    if (k.ends_with("_time_s") || k == "realtime_factor") ++timing_keys;
  EXPECT_EQ(timing_keys, 4);
  set_timings(m, 12.0, 0.0, 0.0, 0.0);
  EXPECT_EQ(m.realtime_factor, 0.0);
}

TEST(RunReportTest, HeadlessTimingsSplitTheWallClockFromTheStepping) {
  const config::RunConfig c =
      parse(json{{"scenario", "hover"}, {"controller", {{"type", "pid"}}}, {"duration", 2.0}});
  const HeadlessResult r = run_headless(c, nullptr);
  const sim::Metrics& m = r.metrics;
  EXPECT_GT(m.compute_time_s, 0.0);
  EXPECT_LE(m.compute_time_s, m.wall_time_s);
  EXPECT_GT(m.cpu_time_s, 0.0);
  EXPECT_DOUBLE_EQ(m.realtime_factor, r.outcome.t / m.wall_time_s);
}

TEST(RunReportTest, TheErrorIsTheEnginesReason) {
  EXPECT_FALSE(run_error(""));
  const config::RunConfig c = parse(json{{"scenario", "hover"},
                                         {"controller", {{"type", "pid"}}},
                                         {"duration", 2.0},
                                         {"initial_state", {{"z", 5.0}, {"phi", 1.45}}}});
  const HeadlessResult r = run_headless(c, nullptr);
  ASSERT_EQ(r.outcome.status, RunStatus::diverged);
  // The reason, then the judge's cause: feasible and never saturated for long, so unstable.
  EXPECT_EQ(run_error(r.outcome.reason), std::optional<std::string>(r.outcome.reason));
  EXPECT_EQ(r.outcome.reason.rfind("tilt exceeded 80 deg; unstable: feasible throughout", 0), 0u)
      << r.outcome.reason;
}

TEST(EngineMessagesTest, EventTextsQuoteNumbersInTheirShortestFullText) {
  Simulation sim(parse(json{{"scenario", "hover"}, {"controller", {{"type", "pid"}}}}));
  sim.advance(10, nullptr);
  sim.command_gust({0.123456789, 0.0, -2.5}, 0.1 + 0.2);
  sim.command_mass(1.0 / 3.0);
  ASSERT_EQ(sim.events().size(), 2u);
  // %g would have said 0.123457 and 0.3: numbers that do not read back as the ones applied.
  EXPECT_EQ(sim.events()[0].detail, "[0.123456789, 0, -2.5] m/s^2 for 0.30000000000000004 s");
  EXPECT_EQ(sim.events()[1].detail, "mass x0.3333333333333333");
}

}  // namespace
}  // namespace octosim::engine
