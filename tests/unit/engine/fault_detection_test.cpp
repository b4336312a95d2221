// Fault detection and isolation in flight (fdi): rotor losses the allocator is not told of, found
// from the IMU through the EKF, against the same flights with the allocator informed; and no
// false alarm over the paper's whole test.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "config/run_config_json.hpp"
#include "engine/run_report.hpp"
#include "engine/simulation.hpp"
#include "engine_test_util.hpp"
#include "fdi_expectations.hpp"

namespace octosim::engine {
namespace {

using nlohmann::json;
using testing::parse;

/// sensor_fusion cut short: hovering at 2 m when the rotor goes at 9 s, the x step from 10 s.
HeadlessResult fly_fault(int rotor, double lambda, bool known) {
  return run_headless(
      parse(
          json{{"scenario", "sensor_fusion"},
               {"duration", 15.0},
               {"faults",
                {{{"t", 9.0}, {"rotor", rotor}, {"effectiveness", lambda}, {"known_to_allocator", known}}}}}),
      nullptr);
}

double max_position_error(const sim::Metrics& m) {
  return std::max({m.max_abs_error[sim::kMx], m.max_abs_error[sim::kMy], m.max_abs_error[sim::kMz]});
}

/// Isolated within 0.25 s, λ̂ within `lambda_tol`; with `compare`, flown no worse than with the
/// allocator told at the fault (+ 1 mm).
void expect_isolated(int rotor, double lambda, double lambda_tol, bool compare) {
  const std::string what = "rotor " + std::to_string(rotor) + ", λ = " + std::to_string(lambda);
  const HeadlessResult found = fly_fault(rotor, lambda, false);
  ASSERT_EQ(found.outcome.status, RunStatus::completed) << what << ": " << found.outcome.reason;
  ASSERT_TRUE(found.metrics.fdi) << what;
  const sim::FdiMetrics& f = *found.metrics.fdi;
  testing::expect_isolated_once(f, rotor, what);
  if (::testing::Test::HasFatalFailure()) return;
  EXPECT_NEAR(*f.lambda_hat, lambda, lambda_tol) << what;
  if (!compare) return;
  const HeadlessResult informed = fly_fault(rotor, lambda, true);
  EXPECT_LE(max_position_error(found.metrics), max_position_error(informed.metrics) + 1e-3) << what;
  // The informed flight has nothing to find.
  ASSERT_TRUE(informed.metrics.fdi) << what;
  EXPECT_EQ(informed.metrics.fdi->detections, 0) << what;
}

TEST(FaultDetectionTest, EachLostRotorIsFoundWithinAQuarterSecondAndFlownAsIfTheAllocatorKnew) {
  for (int rotor = 1; rotor <= 8; ++rotor) expect_isolated(rotor, 0.0, 0.05, true);
}

TEST(FaultDetectionTest, APartialLossIsEstimatedNotOnlyDetected) {
  for (int rotor = 1; rotor <= 8; ++rotor) expect_isolated(rotor, 0.5, 0.1, false);
}

TEST(FaultDetectionTest, TheEventsSayWhichRotorAndItsEstimate) {
  const HeadlessResult r =
      run_headless(parse(json{{"scenario", "sensor_fusion"}, {"duration", 31.0}}), nullptr);
  ASSERT_EQ(r.outcome.status, RunStatus::completed) << r.outcome.reason;
  ASSERT_EQ(r.events.size(), 3u);
  EXPECT_EQ(r.events[0].kind, "fault");
  EXPECT_EQ(r.events[1].kind, "fault_detected");
  EXPECT_NEAR(r.events[1].t, 30.03, 0.02);
  // The texts quote the estimate and the event's own t as the shortest text that reads back
  // exactly (never rounded to two places: "30.03" for t = 30.032 disagreed with the event's t).
  const auto quoted = [](const std::string& text, const std::string& prefix, double t) {
    EXPECT_EQ(text.rfind(prefix, 0), 0u) << text;
    const std::string tail = " at t = " + config::shortest(t) + " s";
    ASSERT_GE(text.size(), prefix.size() + tail.size()) << text;
    EXPECT_EQ(text.substr(text.size() - tail.size()), tail) << text;
    const double lambda_hat =
        std::stod(text.substr(prefix.size(), text.size() - prefix.size() - tail.size()));
    EXPECT_LT(lambda_hat, 0.01) << text;
    EXPECT_EQ(config::shortest(lambda_hat),
              text.substr(prefix.size(), text.size() - prefix.size() - tail.size()));
  };
  quoted(r.events[1].detail, "fault detected: rotor 3, λ̂ = ", r.events[1].t);
  EXPECT_EQ(r.events[2].kind, "fault_estimate");
  quoted(r.events[2].detail, "rotor 3: λ̂ = ", r.events[2].t);
  const json m = metrics_to_json(r.metrics);
  EXPECT_EQ(m["fdi"]["detected_rotor"], 3);
  EXPECT_EQ(m["fdi"]["false_alarms"], 0);
}

TEST(FaultDetectionTest, NoFalseAlarmOverThePapersTestOnEstimatedStates) {
  // Sensor noise, the wind and torque of (88), the +50 % mass and +75 % inertia at 60 s.
  for (const char* model : {"imu_mocap", "imu_gnss"}) {
    const HeadlessResult r = run_headless(parse(json{{"scenario", "paper"},
                                                     {"sensors", {{"model", model}}},
                                                     {"estimator", {{"type", "ekf"}}},
                                                     {"fdi", {{"enabled", true}}}}),
                                          nullptr);
    ASSERT_EQ(r.outcome.status, RunStatus::completed) << model << ": " << r.outcome.reason;
    ASSERT_TRUE(r.metrics.fdi) << model;
    EXPECT_EQ(r.metrics.fdi->detections, 0) << model;
    EXPECT_FALSE(r.metrics.fdi->detected_rotor) << model;
  }
}

TEST(FaultDetectionTest, TheDetectorLearnsTheInertiaItsPriorDoesNotKnow) {
  const config::RunConfig c = parse(json{{"scenario", "paper"},
                                         {"duration", 70.0},
                                         {"sensors", {{"model", "imu_gnss"}}},
                                         {"estimator", {{"type", "ekf"}}},
                                         {"fdi", {{"enabled", true}}}});
  Simulation sim(c);
  sim.advance(sim.total_steps(), nullptr);
  ASSERT_NE(sim.fault_detector(), nullptr);
  // γ = 1 − J_prior / J_true = 1 − 1/1.75 in roll and pitch, where the manoeuvres show it.
  EXPECT_NEAR(sim.fault_detector()->inertia_ratio()[0], 0.43, 0.1);
  EXPECT_NEAR(sim.fault_detector()->inertia_ratio()[1], 0.43, 0.1);
}

TEST(FaultDetectionTest, FdiOffFliesBitForBitAsWithoutTheBlock) {
  json with = {{"scenario", "rotor_failure"}, {"duration", 35.0}, {"record_every", 50}};
  json without = with;
  with["fdi"] = {{"enabled", false}, {"threshold", 3.0}};
  for (const json& extra :
       {json::object(), json{{"sensors", {{"model", "imu_mocap"}}}, {"estimator", {{"type", "ekf"}}}}}) {
    json a = with, b = without;
    a.update(extra);
    b.update(extra);
    testing::RowCollector ra, rb;
    const HeadlessResult x = run_headless(parse(a), &ra), y = run_headless(parse(b), &rb);
    ASSERT_EQ(ra.rows.size(), rb.rows.size());
    for (std::size_t i = 0; i < ra.rows.size(); ++i) {
      ASSERT_EQ(ra.rows[i].size, rb.rows[i].size);
      for (int k = 0; k < ra.rows[i].size; ++k) ASSERT_EQ(ra.rows[i].v[k], rb.rows[i].v[k]) << i << " " << k;
    }
    EXPECT_EQ(x.events.size(), y.events.size());
    EXPECT_FALSE(x.metrics.fdi);
    EXPECT_FALSE(metrics_to_json(x.metrics).contains("fdi"));
  }
}

}  // namespace
}  // namespace octosim::engine
