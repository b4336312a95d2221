// What the flight stack at its defaults achieves on `paper` (docs/model.md §11), asserted on the
// deterministic metrics of whole runs: with plant.motor_tau 0 the applied thrust is the commanded
// one, so the `chattering` metric measures what the controller commands. The aim, 10 × the
// true-state figure (5.4e-4 N), is not reached (docs/model.md §11 says why): these bounds hold
// what is reached, so a change that loses it fails.
#include <gtest/gtest.h>

#include <algorithm>

#include "config/presets.hpp"
#include "engine/run_report.hpp"

namespace octosim::engine {
namespace {

config::RunConfig paper_with(sim::SensorSuiteModel model, bool stack) {
  config::RunConfig c = *config::preset("paper");
  c.plant.motor_tau = 0.0;
  c.sensors.model = model;
  c.estimator.type = estimation::EstimatorType::ekf;
  c.controller.stack.enabled = stack;  // at its defaults
  return c;
}

double max_position_error(const sim::Metrics& m) {
  return std::max({m.max_abs_error[sim::kMx], m.max_abs_error[sim::kMy], m.max_abs_error[sim::kMz]});
}

TEST(FlightStackTargetsTest, MotionCaptureAndEkfCommandSmoothThrustAndKeepTheAccuracy) {
  const HeadlessResult r = run_headless(paper_with(sim::SensorSuiteModel::imu_mocap, true), nullptr);
  ASSERT_EQ(r.outcome.status, RunStatus::completed) << r.outcome.reason;
  EXPECT_LE(r.metrics.chattering, 9e-4);  // [N]; 0.185 N with the stack off
  for (int a : {sim::kMx, sim::kMy, sim::kMz}) EXPECT_LE(r.metrics.rmse[a], 2e-3) << sim::kMetricAxisNames[a];
  EXPECT_LE(max_position_error(r.metrics), 20e-3);
}

TEST(FlightStackTargetsTest, RtkGnssAndEkfCommandSmoothThrustAndKeepTheAccuracy) {
  const HeadlessResult off = run_headless(paper_with(sim::SensorSuiteModel::imu_gnss, false), nullptr);
  const HeadlessResult on = run_headless(paper_with(sim::SensorSuiteModel::imu_gnss, true), nullptr);
  ASSERT_EQ(on.outcome.status, RunStatus::completed) << on.outcome.reason;
  EXPECT_LE(on.metrics.chattering, 4e-3);  // [N]
  EXPECT_LE(on.metrics.chattering, off.metrics.chattering / 40.0);
  // No worse than the law flying the same sensors unfiltered (x 5.61 mm when this was written).
  for (int a : {sim::kMx, sim::kMy, sim::kMz})
    EXPECT_LE(on.metrics.rmse[a], off.metrics.rmse[a]) << sim::kMetricAxisNames[a];
}

}  // namespace
}  // namespace octosim::engine
