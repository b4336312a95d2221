#include "engine/internals.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <utility>

#include "config/run_config_json.hpp"
#include "engine/internals_json.hpp"
#include "engine_test_util.hpp"

namespace octosim::engine {
namespace {

using nlohmann::json;

using testing::parse;
using testing::RowCollector;

bool same_rows(const std::vector<TelemetryRow>& a, const std::vector<TelemetryRow>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].size != b[i].size || std::memcmp(a[i].v.data(), b[i].v.data(), sizeof(double) * a[i].size) != 0)
      return false;
  return true;
}

class InternalsEngineTest : public ::testing::TestWithParam<const char*> {};

// A flight whose internals are taken after every step, of every axis, records the same bits as
// one nobody watches.
TEST_P(InternalsEngineTest, TakingInternalsEveryStepChangesNoBitOfTheRun) {
  const config::RunConfig c = parse(json{
      {"scenario", "paper"}, {"controller", {{"type", GetParam()}}}, {"duration", 3.0}, {"record_every", 1}});
  RowCollector watched_rows, alone_rows;
  Simulation watched(c), alone(c);
  InternalsSnapshot snap;
  int taken = 0;
  while (!watched.finished()) {
    watched.advance(1, &watched_rows);
    for (std::size_t a = 0; a < control::kAxes; ++a)
      taken += take_internals(watched, c.controller.type, static_cast<control::Axis>(a), snap) ? 1 : 0;
  }
  alone.advance(1 << 30, &alone_rows);
  EXPECT_EQ(taken, 6 * 3000);
  EXPECT_EQ(watched_rows.rows.size(), 3000u);
  EXPECT_TRUE(same_rows(watched_rows.rows, alone_rows.rows));
}

INSTANTIATE_TEST_SUITE_P(Controllers, InternalsEngineTest,
                         ::testing::Values("it2_adaptive", "t1_adaptive", "smc", "pid"));

// The rows' type-reduced ends (Fhat_yl_<axis>, ...) are the ones the snapshot of that step shows,
// and F̂, ĝ are their midpoints; a type-1 law's intervals are points, an IT2 law's are not.
class IntervalColumnsTest : public ::testing::TestWithParam<const char*> {};

TEST_P(IntervalColumnsTest, TheRowsIntervalsAreTheSnapshotsTypeReducedEnds) {
  const std::string type = GetParam();
  const config::RunConfig c = parse(
      json{{"scenario", "paper"}, {"controller", {{"type", type}}}, {"duration", 1.5}, {"record_every", 1}});
  const std::vector<std::string> names = telemetry_columns(true);
  auto col = [&](const std::string& n) {
    const auto it = std::find(names.begin(), names.end(), n);
    if (it == names.end()) throw std::logic_error("no column " + n);
    return static_cast<std::size_t>(it - names.begin());
  };
  Simulation sim(c);
  RowCollector rows;
  InternalsSnapshot snap;
  double widest = 0.0;
  while (!sim.finished()) {
    sim.advance(1, &rows);
    const TelemetryRow& r = rows.rows.back();
    ASSERT_EQ(r.size, static_cast<int>(names.size()));
    for (std::size_t a = 0; a < control::kAxes; ++a) {
      ASSERT_TRUE(take_internals(sim, c.controller.type, static_cast<control::Axis>(a), snap));
      const std::string ax = control::kAxisNames[a];
      const double fl = r.v[col("Fhat_yl_" + ax)], fr = r.v[col("Fhat_yr_" + ax)];
      const double gl = r.v[col("ghat_yl_" + ax)], gr = r.v[col("ghat_yr_" + ax)];
      ASSERT_EQ(fl, snap.in.f.yl) << ax << " at t = " << r.v[0];
      ASSERT_EQ(fr, snap.in.f.yr) << ax;
      ASSERT_EQ(gl, snap.in.g.yl) << ax;
      ASSERT_EQ(gr, snap.in.g.yr) << ax;
      ASSERT_EQ(r.v[col("Fhat_" + ax)], 0.5 * (fl + fr)) << ax;
      ASSERT_EQ(r.v[col("ghat_" + ax)], 0.5 * (gl + gr)) << ax;
      widest = std::max({widest, std::abs(fr - fl), std::abs(gr - gl)});
    }
  }
  if (type == "t1_adaptive")
    EXPECT_EQ(widest, 0.0);
  else
    EXPECT_GT(widest, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(AdaptiveControllers, IntervalColumnsTest,
                         ::testing::Values("it2_adaptive", "t1_adaptive"));

TEST(InternalsTest, AReflightGivesTheSnapshotOfTheFlightAtThatStep) {
  const config::RunConfig c =
      parse(json{{"scenario", "paper"}, {"controller", {{"type", "it2_adaptive"}}}, {"duration", 2.0}});
  Simulation sim(c);
  RowCollector rows;
  sim.advance(1235, &rows);  // steps 0..1234
  InternalsSnapshot live;
  ASSERT_TRUE(take_internals(sim, c.controller.type, control::Axis::theta, live));
  EXPECT_EQ(live.step, 1234);
  EXPECT_EQ(live.t, 1234 * c.dt_control);
  EXPECT_EQ(step_at(c, live.t), 1234);

  const Reflight r = fly_to_step(c, 1234, control::Axis::theta);
  ASSERT_TRUE(r.reached);
  ASSERT_TRUE(r.has_snapshot);
  EXPECT_EQ(internals_to_json(r.snapshot), internals_to_json(live));
  ASSERT_TRUE(r.row.has_value());
  EXPECT_EQ(r.row->v[0], 1230 * c.dt_control);  // the last row recorded (every 10 steps)
  EXPECT_TRUE(same_rows({*r.row}, {rows.rows.back()}));

  const Reflight beyond = fly_to_step(c, 5000, control::Axis::x);
  EXPECT_FALSE(beyond.reached);
  EXPECT_FALSE(beyond.has_snapshot);
}

TEST(InternalsTest, ACursorFliesOnAsAFreshReflightWould) {
  const config::RunConfig c =
      parse(json{{"scenario", "paper"}, {"controller", {{"type", "it2_adaptive"}}}, {"duration", 2.0}});
  ReflightCursor cursor(c);
  EXPECT_EQ(cursor.last_step(), -1);
  for (const auto& [step, axis] : {std::pair{200LL, control::Axis::x}, std::pair{200LL, control::Axis::psi},
                                   std::pair{655LL, control::Axis::z}, std::pair{1999LL, control::Axis::y}}) {
    const Reflight on = cursor.fly_to(step, axis);
    const Reflight fresh = fly_to_step(c, step, axis);
    ASSERT_TRUE(on.reached && on.has_snapshot && fresh.has_snapshot) << step;
    EXPECT_EQ(cursor.last_step(), step);
    EXPECT_EQ(internals_to_json(on.snapshot), internals_to_json(fresh.snapshot)) << step;
    ASSERT_TRUE(on.row && fresh.row);
    EXPECT_TRUE(same_rows({*on.row}, {*fresh.row})) << step;
  }
  EXPECT_THROW(cursor.fly_to(100, control::Axis::x), std::logic_error);
  EXPECT_FALSE(cursor.fly_to(2500, control::Axis::x).reached);  // past the end
}

TEST(InternalsTest, TheSnapshotAtARecordedStepHasItsRowsT) {
  const config::RunConfig c = parse(json{{"scenario", "hover"}, {"duration", 1.0}, {"record_every", 10}});
  Simulation sim(c);
  RowCollector rows;
  sim.advance(501, &rows);
  InternalsSnapshot s;
  ASSERT_TRUE(take_internals(sim, c.controller.type, control::Axis::x, s));
  EXPECT_EQ(s.t, rows.rows.back().v[0]);
}

TEST(InternalsJsonTest, TheContractsShape) {
  const config::RunConfig c =
      parse(json{{"scenario", "paper"},
                 {"controller", {{"type", "it2_adaptive"}, {"fou", "uncertain_mean"}}},
                 {"duration", 1.0}});
  const Reflight r = fly_to_step(c, 300, control::Axis::phi);
  ASSERT_TRUE(r.has_snapshot);
  const json j = internals_to_json(r.snapshot);
  EXPECT_EQ(j["axis"], "phi");
  EXPECT_EQ(j["controller"], "it2_adaptive");
  EXPECT_EQ(j["step"], 300);
  EXPECT_EQ(j["t"], 300 * c.dt_control);
  EXPECT_EQ(j["fou"]["kind"], "uncertain_mean");
  EXPECT_EQ(j["fou"]["delta"], 0.2);
  ASSERT_EQ(j["inputs"].size(), 2u);
  EXPECT_EQ(j["inputs"][0]["name"], "phi");
  EXPECT_EQ(j["inputs"][0]["unit"], "rad");
  EXPECT_EQ(j["inputs"][1]["name"], "phi_dot");
  EXPECT_EQ(j["inputs"][1]["unit"], "rad/s");
  for (const auto& in : j["inputs"]) {
    EXPECT_EQ(in["centers"].size(), 7u);
    EXPECT_EQ(in["grades"]["lower"].size(), 7u);
    EXPECT_EQ(in["grades"]["upper"].size(), 7u);
    EXPECT_TRUE(in["sigma"].is_number());
    EXPECT_TRUE(in["value"].is_number());
  }
  for (const char* k : {"firing"}) {
    EXPECT_EQ(j[k]["lower"].size(), 49u);
    EXPECT_EQ(j[k]["upper"].size(), 49u);
  }
  for (const char* k : {"theta_F", "theta_g"}) {
    EXPECT_EQ(j[k]["left"].size(), 49u);
    EXPECT_EQ(j[k]["right"].size(), 49u);
  }
  // rule (i, j) at 7 i + j: the product of input 0's grade i and input 1's grade j
  const double g03 =
      j["inputs"][0]["grades"]["upper"][0].get<double>() * j["inputs"][1]["grades"]["upper"][3].get<double>();
  EXPECT_EQ(j["firing"]["upper"][3].get<double>(), g03);
  for (const char* k : {"F", "g"}) {
    const json& t = j["type_reduced"][k];
    for (const char* f : {"yl", "yr", "value"}) EXPECT_TRUE(t[f].is_number()) << k << f;
    EXPECT_TRUE(t["kl"].is_number_integer());
    EXPECT_TRUE(t["kr"].is_number_integer());
  }
  EXPECT_EQ(j["hitting"]["eta"], c.controller.adaptive.axes[3].eta);
  EXPECT_TRUE(j["projection"]["g_frozen"].is_boolean());
  EXPECT_TRUE(j["projection"]["theta_g_at_bound"].is_number_integer());
  EXPECT_TRUE(j["projection"]["theta_F_at_bound"].is_number_integer());
  for (const char* k : {"e", "e_dot", "s", "c", "u"}) EXPECT_TRUE(j[k].is_number()) << k;
  EXPECT_FALSE(j.contains("terms"));
}

TEST(InternalsJsonTest, BaselinesHaveTermsAndNonFiniteIsNull) {
  const config::RunConfig c =
      parse(json{{"scenario", "hover"}, {"controller", {{"type", "pid"}}}, {"duration", 1.0}});
  Reflight r = fly_to_step(c, 100, control::Axis::z);
  ASSERT_TRUE(r.has_snapshot);
  json j = internals_to_json(r.snapshot);
  EXPECT_EQ(j["controller"], "pid");
  EXPECT_TRUE(j["s"].is_null());
  EXPECT_TRUE(j["terms"]["p"].is_number());
  EXPECT_TRUE(j["terms"]["accel"].is_number());
  EXPECT_FALSE(j.contains("firing"));
  r.snapshot.in.u = std::nan("");
  EXPECT_TRUE(internals_to_json(r.snapshot)["u"].is_null());
}

TEST(InternalsTest, AxisNames) {
  EXPECT_EQ(axis_from_name("theta"), control::Axis::theta);
  EXPECT_EQ(axis_from_name("x"), control::Axis::x);
  EXPECT_FALSE(axis_from_name("X").has_value());
  EXPECT_FALSE(axis_from_name("").has_value());
}

}  // namespace
}  // namespace octosim::engine
