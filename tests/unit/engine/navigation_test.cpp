#include "engine/navigation.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "config/presets.hpp"
#include "engine/run_report.hpp"
#include "engine/simulation.hpp"

namespace octosim::engine {
namespace {

config::RunConfig paper_with(sim::SensorSuiteModel model) {
  config::RunConfig c = *config::preset("paper");
  c.sensors.model = model;
  c.estimator.type = estimation::EstimatorType::ekf;
  return c;
}

TEST(NavigationTest, IdealSensorsWithoutAnEstimatorKeepTheirColumns) {
  const config::RunConfig c = *config::preset("paper");
  EXPECT_EQ(run_telemetry_columns(c), telemetry_columns(true));
  EXPECT_EQ(csv_header(run_telemetry_columns(c)), csv_header(true));
  Simulation sim(c);
  EXPECT_FALSE(sim.navigation().estimating());
  sim.advance(100, nullptr);
  EXPECT_FALSE(sim.metrics().estimation.has_value());
  EXPECT_FALSE(metrics_to_json(sim.metrics()).contains("estimation"));
}

TEST(NavigationTest, PaperOnMotionCaptureAndTheEkfFliesAsWellAsOnTheTrueState) {
  const HeadlessResult r = run_headless(paper_with(sim::SensorSuiteModel::imu_mocap), nullptr);
  ASSERT_EQ(r.outcome.status, RunStatus::completed) << r.outcome.reason;
  EXPECT_LT(r.metrics.rmse[sim::kMx], 0.005);  // the aim; 1.59 mm on the true state
  EXPECT_LT(r.metrics.rmse[sim::kMy], 0.005);
  ASSERT_TRUE(r.metrics.estimation);
  const sim::EstimationMetrics& e = *r.metrics.estimation;
  EXPECT_LT(e.position_rmse_3d, 0.001);
  EXPECT_LT(e.attitude_rmse, 0.005);
  // Consistency: about 95 % of the once-a-second NEES samples in the χ²(15) 95 % interval.
  EXPECT_EQ(e.nees_samples, 119);
  EXPECT_GE(e.nees_in_bounds, 0.90);
  EXPECT_GT(e.nees_mean, 15.0 * 0.7);  // not grossly pessimistic
}

TEST(NavigationTest, PaperOnRtkGnssHasAConsistentFilter) {
  const HeadlessResult r = run_headless(paper_with(sim::SensorSuiteModel::imu_gnss), nullptr);
  ASSERT_EQ(r.outcome.status, RunStatus::completed) << r.outcome.reason;
  ASSERT_TRUE(r.metrics.estimation);
  const sim::EstimationMetrics& e = *r.metrics.estimation;
  EXPECT_GE(e.nees_mean, e.nees_mean_bounds[0]);
  EXPECT_LE(e.nees_mean, e.nees_mean_bounds[1]);
  EXPECT_GE(e.nees_in_bounds, 0.90);
  EXPECT_LT(r.metrics.rmse[sim::kMx], 0.01);
}

// A filter told its sensors are perfect must not trust them into a singular covariance (it did:
// tilt past 80° at 0.67 s on noise-free RTK). With every noise, bias and drift at 0 the estimate
// is the truth, so the flight is the true state's to within rounding.
TEST(NavigationTest, NoiseFreeSensorsFlyAsTheTrueState) {
  config::RunConfig truth = *config::preset("paper");
  truth.duration = 30.0;
  const HeadlessResult ideal = run_headless(truth, nullptr);
  ASSERT_EQ(ideal.outcome.status, RunStatus::completed) << ideal.outcome.reason;
  for (const sim::SensorSuiteModel model :
       {sim::SensorSuiteModel::imu_gnss, sim::SensorSuiteModel::imu_mocap}) {
    config::RunConfig c = paper_with(model);
    c.duration = truth.duration;
    sim::ImuConfig& imu = c.sensors.imu;
    imu.gyro_noise_density = imu.accel_noise_density = 0.0;
    imu.gyro_bias_walk = imu.accel_bias_walk = 0.0;
    imu.gyro_turn_on_bias = imu.accel_turn_on_bias = 0.0;
    c.sensors.gnss.horizontal_std = c.sensors.gnss.vertical_std = c.sensors.gnss.velocity_std = 0.0;
    c.sensors.mocap.position_std = 0.0;
    c.sensors.baro.noise_std = c.sensors.baro.drift = 0.0;
    c.sensors.mag.heading_std = 0.0;
    const HeadlessResult r = run_headless(c, nullptr);
    ASSERT_EQ(r.outcome.status, RunStatus::completed) << r.outcome.reason;
    ASSERT_TRUE(r.metrics.estimation);
    EXPECT_LT(r.metrics.estimation->position_rmse_3d, 1e-6);
    EXPECT_LT(r.metrics.estimation->attitude_rmse, 1e-6);
    for (const int axis : {sim::kMx, sim::kMy, sim::kMz})
      EXPECT_NEAR(r.metrics.rmse[axis], ideal.metrics.rmse[axis], 0.01 * ideal.metrics.rmse[axis]);
  }
}

TEST(NavigationTest, RowsCarryTheNavigationColumns) {
  struct Count final : TelemetrySink {
    int size = 0;
    void row(const TelemetryRow& r) override { size = r.size; }
  } sink;
  config::RunConfig c = paper_with(sim::SensorSuiteModel::imu_mocap);
  c.duration = 1.0;
  Simulation sim(c);
  sim.advance(sim.total_steps(), &sink);
  EXPECT_EQ(sink.size, static_cast<int>(run_telemetry_columns(c).size()));
  EXPECT_EQ(sink.size, kMaxColumns + kNavigationColumns - kGnssVelocityColumns + kCommandedColumns);
  c.sensors.model = sim::SensorSuiteModel::imu_gnss;
  EXPECT_EQ(run_telemetry_columns(c).size(), static_cast<std::size_t>(kRowCapacity - kBatteryColumns));
  c.battery.enabled = true;  // the widest row: GNSS velocities and the battery's columns
  EXPECT_EQ(run_telemetry_columns(c).size(), static_cast<std::size_t>(kRowCapacity));
}

TEST(NavigationTest, ChiSquareQuantilesAreCloseToTheTables) {
  const auto b = chi_square_95(15.0);  // tables: 6.262, 27.488
  EXPECT_NEAR(b[0], 6.262, 0.03);
  EXPECT_NEAR(b[1], 27.488, 0.03);
}

}  // namespace
}  // namespace octosim::engine
