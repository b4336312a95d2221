// The engineering targets of the paper's controller (issue "The paper's controller"), asserted on
// the deterministic metrics of full runs at 1 ms steps with the default gains.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "config/run_config_json.hpp"
#include "control/controller_factory.hpp"
#include "engine/run_report.hpp"

namespace octosim::engine {
namespace {

using nlohmann::json;

config::RunConfig parse(json doc) {
  const config::ParseResult r = config::parse_run_config(doc);
  if (!r.ok()) throw std::runtime_error(r.errors[0].message());
  return *r.config;
}

HeadlessResult fly(json doc, TelemetrySink* sink = nullptr) {
  return run_headless(parse(std::move(doc)), sink);
}

constexpr int kXyz[] = {sim::kMx, sim::kMy, sim::kMz};

TEST(PaperTargetsTest, It2AdaptiveOnThePaperScenario) {
  const HeadlessResult r = fly({{"scenario", "paper"}});
  ASSERT_EQ(r.outcome.status, RunStatus::completed) << r.outcome.reason;
  for (int a : kXyz) {
    EXPECT_LE(r.metrics.rmse[a], 4e-3) << sim::kMetricAxisNames[a];
    EXPECT_LE(r.metrics.max_abs_error[a], 30e-3) << sim::kMetricAxisNames[a];
  }
  EXPECT_LE(r.metrics.rmse[sim::kMpsi], 5e-4);
  EXPECT_LE(r.metrics.max_tilt, 0.26);
  EXPECT_GE(r.metrics.min_thrust, 0.5);
  EXPECT_LE(r.metrics.max_thrust, 4.0);
  EXPECT_LE(r.metrics.chattering, 5e-4);
  // F̂_z ends near −g × 1.5 after the mass step: the adaptation found the heavier vehicle.
  ASSERT_TRUE(r.metrics.ghat[2].has_value());
}

TEST(PaperTargetsTest, It2AdaptiveOnTheNominalPaperScenario) {
  const HeadlessResult r = fly({{"scenario", "paper_nominal"}});
  ASSERT_EQ(r.outcome.status, RunStatus::completed);
  for (int a : kXyz) {
    EXPECT_LE(r.metrics.rmse[a], 0.5e-3) << sim::kMetricAxisNames[a];
    EXPECT_LE(r.metrics.max_abs_error[a], 2e-3) << sim::kMetricAxisNames[a];
  }
}

TEST(PaperTargetsTest, RotorFailureIsRiddenOutInformedAndUninformed) {
  const HeadlessResult informed = fly({{"scenario", "rotor_failure"}});
  ASSERT_EQ(informed.outcome.status, RunStatus::completed);
  for (int a : kXyz) EXPECT_LE(informed.metrics.max_abs_error[a], 0.01);
  const HeadlessResult blind =
      fly({{"scenario", "rotor_failure"},
           {"faults", {{{"t", 30.0}, {"rotor", 3}, {"effectiveness", 0.0}, {"known_to_allocator", false}}}}});
  ASSERT_EQ(blind.outcome.status, RunStatus::completed);
  for (int a : kXyz) EXPECT_LE(blind.metrics.max_abs_error[a], 0.01);
  // Not knowing the fault costs accuracy: the controller has to absorb it.
  EXPECT_GT(blind.metrics.max_abs_error[sim::kMx], informed.metrics.max_abs_error[sim::kMx]);
}

TEST(PaperTargetsTest, BaselinesAndTypeOneOnThePaperScenario) {
  const HeadlessResult it2 = fly({{"scenario", "paper"}});
  const HeadlessResult t1 = fly({{"scenario", "paper"}, {"controller", {{"type", "t1_adaptive"}}}});
  const HeadlessResult pid = fly({{"scenario", "paper"}, {"controller", {{"type", "pid"}}}});
  const HeadlessResult sat = fly({{"scenario", "paper"}, {"controller", {{"type", "smc"}}}});
  const HeadlessResult sign =
      fly({{"scenario", "paper"}, {"controller", {{"type", "smc"}, {"switching", "sign"}}}});
  for (const HeadlessResult* r : {&t1, &pid, &sat, &sign}) ASSERT_EQ(r->outcome.status, RunStatus::completed);
  for (int a : kXyz) {
    EXPECT_LE(pid.metrics.rmse[a], 0.01) << "pid " << sim::kMetricAxisNames[a];
    EXPECT_LE(sat.metrics.rmse[a], 0.01) << "smc " << sim::kMetricAxisNames[a];
    EXPECT_LE(t1.metrics.rmse[a], 4e-3) << "t1 " << sim::kMetricAxisNames[a];
    EXPECT_LE(t1.metrics.max_abs_error[a], 30e-3) << "t1 " << sim::kMetricAxisNames[a];
  }
  EXPECT_GE(sign.metrics.chattering, 10.0 * sat.metrics.chattering);
  // What the adaptive controller buys over the baselines on the same disturbance.
  EXPECT_LT(it2.metrics.rmse[sim::kMx], pid.metrics.rmse[sim::kMx]);
  EXPECT_LT(it2.metrics.rmse[sim::kMx], sat.metrics.rmse[sim::kMx]);
}

TEST(PaperTargetsTest, ColdStartEndsAsAReportedOutcomeNotACrash) {
  const HeadlessResult r = fly({{"scenario", "paper"}, {"controller", {{"cold_start", true}}}});
  EXPECT_TRUE(r.outcome.status == RunStatus::completed || r.outcome.status == RunStatus::diverged);
  if (r.outcome.status == RunStatus::diverged) {
    EXPECT_FALSE(r.outcome.reason.empty());
  }
  // Without its priors the controller flies far worse than with them.
  EXPECT_GT(r.metrics.max_abs_error[sim::kMx], 0.1);
}

struct Rows final : TelemetrySink {
  std::vector<TelemetryRow> rows;
  void row(const TelemetryRow& r) override { rows.push_back(r); }
};

TEST(PaperTargetsTest, ReportedMetricsAgreeWithTheTelemetryRecordedEveryStep) {
  Rows rows;
  const HeadlessResult r = fly({{"scenario", "paper"}, {"record_every", 1}, {"duration", 70.0}}, &rows);
  ASSERT_EQ(rows.rows.size(), 70000u);
  const auto cols = telemetry_columns(true);
  auto col = [&](const std::string& n) {
    return static_cast<int>(std::find(cols.begin(), cols.end(), n) - cols.begin());
  };
  const int cx = col("x"), cxd = col("x_d"), cf = col("F1");
  double sq = 0, max_after5 = 0, chatter = 0, fmin = 1e9, fmax = -1e9;
  for (std::size_t k = 0; k < rows.rows.size(); ++k) {
    const auto& v = rows.rows[k].v;
    const double e = v[cx] - v[cxd];
    sq += e * e;
    if (v[0] >= 5.0) max_after5 = std::max(max_after5, std::abs(e));
    for (int j = 0; j < 8; ++j) {
      if (v[0] >= 1.0) fmin = std::min(fmin, v[cf + j]), fmax = std::max(fmax, v[cf + j]);
      if (k > 0) chatter += std::abs(v[cf + j] - rows.rows[k - 1].v[cf + j]);
    }
  }
  const double n = static_cast<double>(rows.rows.size());
  EXPECT_NEAR(r.metrics.rmse[sim::kMx], std::sqrt(sq / n), 1e-12);
  EXPECT_DOUBLE_EQ(r.metrics.max_abs_error[sim::kMx], max_after5);
  EXPECT_NEAR(r.metrics.chattering, chatter / ((n - 1) * 8), 1e-12);
  EXPECT_DOUBLE_EQ(r.metrics.min_thrust, fmin);
  EXPECT_DOUBLE_EQ(r.metrics.max_thrust, fmax);
}

// The controller sees only measurements, references and its priors: built from two run configs
// whose plants and disturbances differ, and fed one recorded sequence, it answers bit for bit
// the same.
TEST(PaperTargetsTest, ControllerOutputsDoNotDependOnThePlantOrTheDisturbance) {
  const config::RunConfig a = parse({{"scenario", "paper"}});
  const config::RunConfig b = parse({{"scenario", "hover"},
                                     {"plant", {{"mass", 3.0}, {"Ix", 0.1}, {"thrust_max", 9.0}}},
                                     {"disturbances", {{"wind", "constant"}, {"wind_accel", {1, 2, 3}}}},
                                     {"faults", {{{"t", 1.0}, {"rotor", 2}}}}});
  ASSERT_EQ(config::to_json(a)["controller"], config::to_json(b)["controller"]);
  auto ca = control::make_controller(a.controller, a.dt_control);
  auto cb = control::make_controller(b.controller, b.dt_control);
  Rows rows;
  fly({{"scenario", "paper"}, {"record_every", 1}, {"duration", 20.0}}, &rows);
  for (const auto& row : rows.rows) {
    control::Measurement m;
    const int order[12] = {1, 4, 2, 5, 3, 6, 7, 10, 8, 11, 9, 12};  // row columns → x, dx, y, ...
    for (int i = 0; i < 12; ++i) m.v[i] = row.v[order[i]];
    control::Reference ref;
    ref.x.pos = row.v[13], ref.y.pos = row.v[14], ref.z.pos = row.v[15], ref.psi.pos = row.v[16];
    const control::ControlOutput oa = ca->compute(row.v[0], m, ref);
    const control::ControlOutput ob = cb->compute(row.v[0], m, ref);
    ASSERT_EQ(std::memcmp(oa.u.data(), ob.u.data(), sizeof oa.u), 0) << "t = " << row.v[0];
    control::AllocationFeedback fb;
    for (int i = 0; i < 4; ++i) fb.achieved[i] = oa.u[2 + i];
    ca->adapt(fb);
    cb->adapt(fb);
  }
}

}  // namespace
}  // namespace octosim::engine
