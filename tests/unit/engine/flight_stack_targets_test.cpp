// What the flight stack achieves on `paper` (docs/model.md §11), asserted on the deterministic
// metrics of whole runs. At its defaults (the first two tests) the aim, 10 × the
// true-state figure (5.4e-4 N), is not reached; with the profile config::estimated_flight_stack
// (the output predictor, retuned cutoffs, a softer yaw surface and the disturbance observer) it is
// on motion capture and RTK GNSS (there at a position RMSE 12 % over the unfiltered law's), and the
// realistic presets fly their motors' lag with the stack on.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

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

TEST(FlightStackTargetsTest, MotionCaptureMeetsTheCommandedChatteringTargetWithTheEstimatedProfile) {
  config::RunConfig c = paper_with(sim::SensorSuiteModel::imu_mocap, true);
  config::estimated_flight_stack(c);
  const HeadlessResult r = run_headless(c, nullptr);
  ASSERT_EQ(r.outcome.status, RunStatus::completed) << r.outcome.reason;
  EXPECT_LE(r.metrics.chattering_commanded, 5.4e-4);  // [N]: 10 × the true-state 5.44e-5 N; 4.91e-4
  for (int a : {sim::kMx, sim::kMy, sim::kMz}) EXPECT_LE(r.metrics.rmse[a], 2e-3) << sim::kMetricAxisNames[a];
  EXPECT_LE(max_position_error(r.metrics), 20e-3);  // 11.7 mm
  // With the observer the estimated flight tracks better than the paper's law on the true state
  // (x 1.59 mm, max 17.9 mm): 1.06 mm and 11.7 mm when this was written.
  EXPECT_LE(r.metrics.rmse[sim::kMx], 1.3e-3);
  EXPECT_LE(max_position_error(r.metrics), 14e-3);
}

// The disturbance observer on the true state: the wind of (88) rejected by what the acceleration
// shows, through the +50 % mass and +75 % inertia at 60 s (an observer that scaled the thrust by
// the prior mass horizontally fed the law's tilt back through the attitude loop's lag and lost x
// after 60 s: 68 mm RMSE at 4 Hz). x RMSE 1.64 → 0.78 mm at 4 Hz when this was written.
TEST(FlightStackTargetsTest, TheDisturbanceObserverHalvesThePositionErrorOnTheTrueState) {
  config::RunConfig off = *config::preset("paper");
  off.controller.stack.enabled = true;
  config::RunConfig on = off;
  on.controller.stack.disturbance_cutoff = 4.0;
  const HeadlessResult a = run_headless(off, nullptr);
  const HeadlessResult b = run_headless(on, nullptr);
  ASSERT_EQ(b.outcome.status, RunStatus::completed) << b.outcome.reason;
  for (int ax : {sim::kMx, sim::kMy}) {
    EXPECT_LE(b.metrics.rmse[ax], 0.55 * a.metrics.rmse[ax]) << sim::kMetricAxisNames[ax];
    EXPECT_LE(b.metrics.max_abs_error[ax], 0.6 * a.metrics.max_abs_error[ax]) << sim::kMetricAxisNames[ax];
  }
  EXPECT_LE(b.metrics.rmse[sim::kMz], a.metrics.rmse[sim::kMz]);
  EXPECT_LE(b.metrics.max_tilt, 0.3);
}

// The profile's yaw surface (c 2 against the law's 8) is where a third of its margin comes from: the
// yaw loop's rate gain moves the rotors most per unit of gyro noise (docs/model.md §11).
TEST(FlightStackTargetsTest, TheProfilesSofterYawSurfaceCutsTheChatteringAtTheSameAccuracy) {
  config::RunConfig soft = paper_with(sim::SensorSuiteModel::imu_mocap, true);
  config::estimated_flight_stack(soft);
  config::RunConfig stiff = soft;
  const std::size_t psi = control::idx(control::Axis::psi);
  stiff.controller.adaptive.axes[psi].c = config::RunConfig{}.controller.adaptive.axes[psi].c;
  ASSERT_LT(soft.controller.adaptive.axes[psi].c, stiff.controller.adaptive.axes[psi].c);
  const HeadlessResult s = run_headless(soft, nullptr);
  const HeadlessResult k = run_headless(stiff, nullptr);
  ASSERT_EQ(s.outcome.status, RunStatus::completed) << s.outcome.reason;
  ASSERT_EQ(k.outcome.status, RunStatus::completed) << k.outcome.reason;
  // 4.91e-4 against 6.01e-4 N when this was written
  EXPECT_LE(s.metrics.chattering_commanded, 0.85 * k.metrics.chattering_commanded);
  for (int a : {sim::kMx, sim::kMy, sim::kMz})
    EXPECT_LE(s.metrics.rmse[a], 1.02 * k.metrics.rmse[a]) << sim::kMetricAxisNames[a];
  EXPECT_LE(s.metrics.rmse[sim::kMpsi], 2e-3);  // [rad]; 1.05 mrad (1.07 with c 8)
}

// RTK GNSS: the profile meets the chattering half of the target; the accuracy half (the RMSE of
// the law flying the estimate unfiltered, x 5.61 mm) it does not, and the next test shows why.
// (1.06 mm on motion capture, 1.72 without the observer: the observer test below.)
TEST(FlightStackTargetsTest, RtkGnssMeetsTheCommandedChatteringTargetWithTheEstimatedProfile) {
  config::RunConfig c = paper_with(sim::SensorSuiteModel::imu_gnss, true);
  config::estimated_flight_stack(c);
  ASSERT_EQ(c.controller.adaptive.axes[control::idx(control::Axis::x)].c, 6.0);  // the GNSS variant
  const HeadlessResult r = run_headless(c, nullptr);
  ASSERT_EQ(r.outcome.status, RunStatus::completed) << r.outcome.reason;
  EXPECT_LE(r.metrics.chattering_commanded, 5.4e-4);  // [N]; 4.88e-4 when this was written
  // The price (6.27, 6.80, 5.33 mm when this was written): 12 % over the unfiltered law's x.
  EXPECT_LE(r.metrics.rmse[sim::kMx], 6.5e-3);
  EXPECT_LE(r.metrics.rmse[sim::kMy], 7.0e-3);
  EXPECT_LE(r.metrics.rmse[sim::kMz], 5.6e-3);
  EXPECT_LE(max_position_error(r.metrics), 26e-3);
}

// The same stack letting the EKF's position and velocity corrections through as steps, with the
// law's own x and y surfaces: the unfiltered law's accuracy, at more than 5 × the chattering target.
TEST(FlightStackTargetsTest, OnRtkGnssTheUnsmoothedEstimatesAccuracyCostsFiveTimesTheChatteringTarget) {
  config::RunConfig c = paper_with(sim::SensorSuiteModel::imu_gnss, true);
  config::estimated_flight_stack(c);
  for (control::Axis a : {control::Axis::x, control::Axis::y})
    c.controller.adaptive.axes[control::idx(a)].c = control::AdaptiveAxisConfig{}.c;
  c.estimator.output.position = c.estimator.output.velocity = 0.0;
  const HeadlessResult r = run_headless(c, nullptr);
  ASSERT_EQ(r.outcome.status, RunStatus::completed) << r.outcome.reason;
  EXPECT_LE(r.metrics.rmse[sim::kMx], 5.61e-3);  // 5.28 mm with the observer; the unfiltered law 5.61
  EXPECT_GE(r.metrics.chattering_commanded, 5.0 * 5.4e-4);  // [N]; 3.16e-3 when this was written
}

TEST(FlightStackTargetsTest, TheRealisticPresetFliesItsMotorsLagWithTheStackOn) {
  config::RunConfig c = *config::preset("realistic_paper");
  ASSERT_TRUE(c.controller.stack.enabled);
  const HeadlessResult r = run_headless(c, nullptr);
  ASSERT_EQ(r.outcome.status, RunStatus::completed) << r.outcome.reason;
  // The stack at its defaults tilted over at 16.7 s; without it 0.184 N commanded, 4.2e-3 N applied.
  EXPECT_LE(r.metrics.chattering_commanded, 1e-2);  // [N]
  EXPECT_LE(r.metrics.chattering_applied, 2e-3);    // [N]
  for (int a : {sim::kMx, sim::kMy, sim::kMz}) EXPECT_LE(r.metrics.rmse[a], 2e-3) << sim::kMetricAxisNames[a];
  EXPECT_LE(r.metrics.max_tilt, 0.3);
}

}  // namespace
}  // namespace octosim::engine
