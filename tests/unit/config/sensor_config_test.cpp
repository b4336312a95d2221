#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "config/run_config_json.hpp"
#include "config_test_util.hpp"

namespace octosim::config {
namespace {

using nlohmann::json;

using testing::error_of;

json ekf_on(const char* model) {
  return json{{"sensors", {{"model", model}}}, {"estimator", {{"type", "ekf"}}}};
}

TEST(SensorConfigTest, DefaultsAreTheIdealSensorsAndNoEstimatorWithDatasheetFigures) {
  const ParseResult r = parse_run_config(json::object());
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.config->sensors.model, sim::SensorSuiteModel::ideal);
  EXPECT_EQ(r.config->estimator.type, estimation::EstimatorType::none);
  const json echo = to_json(*r.config);
  EXPECT_EQ(echo["sensors"]["model"], "ideal");
  EXPECT_EQ(echo["sensors"]["gnss_grade"], "rtk");
  EXPECT_EQ(echo["sensors"]["gnss"]["horizontal_std"], nullptr);                           // from the grade
  EXPECT_DOUBLE_EQ(echo["sensors"]["imu"]["gyro_noise_density"].get<double>(), 2.443e-4);  // BMI088
  EXPECT_EQ(echo["estimator"]["type"], "none");
}

TEST(SensorConfigTest, SensorSuitesWithTheEkfParse) {
  EXPECT_EQ(error_of(ekf_on("imu_mocap")), "ok");
  json gnss = ekf_on("imu_gnss");
  gnss["sensors"]["gnss_grade"] = "standard";
  gnss["sensors"]["gnss"] = {{"rate", 5}, {"latency", 0.1}, {"horizontal_std", 0.5}};
  const ParseResult r = parse_run_config(gnss);
  ASSERT_TRUE(r.ok());
  EXPECT_DOUBLE_EQ(r.config->sensors.gnss.figures(r.config->sensors.gnss_grade).horizontal_std, 0.5);
  EXPECT_DOUBLE_EQ(r.config->sensors.gnss.figures(r.config->sensors.gnss_grade).vertical_std, 2.5);
}

TEST(SensorConfigTest, RatesAndLatenciesMustBeWholeControlPeriods) {
  json d = ekf_on("imu_gnss");
  d["sensors"]["gnss"] = {{"rate", 30}};  // 33.3 ms
  EXPECT_EQ(error_of(d).substr(0, 20), "/sensors/gnss/rate: ");
  d["sensors"]["gnss"] = {{"latency", 0.0125}};
  d["dt_control"] = 0.005;
  d["dt_plant"] = 0.001;
  EXPECT_EQ(error_of(d).substr(0, 23), "/sensors/gnss/latency: ");
  json m = ekf_on("imu_mocap");
  m["sensors"]["mocap"] = {{"rate", 3000}};  // faster than the control loop
  EXPECT_EQ(error_of(m).substr(0, 21), "/sensors/mocap/rate: ");
  m["sensors"]["mocap"] = json::object();
  m["sensors"]["baro"] = {{"rate", 70}};
  EXPECT_EQ(error_of(m).substr(0, 20), "/sensors/baro/rate: ");
  // A sensor the model does not use is not checked: ideal runs at any dt_control keep working.
  json ideal = {{"dt_control", 0.003}, {"dt_plant", 0.001}};
  EXPECT_EQ(error_of(ideal), "ok");
}

TEST(SensorConfigTest, NegativeNoiseIsRefused) {
  json d = ekf_on("imu_mocap");
  d["sensors"]["imu"] = {{"gyro_noise_density", -1e-4}};
  EXPECT_EQ(
      error_of(d),
      "/sensors/imu/gyro_noise_density: must be in [0, 1000] rad/s/sqrt(Hz), got -0.0001 rad/s/sqrt(Hz)");
  d["sensors"]["imu"] = json::object();
  d["sensors"]["mocap"] = {{"position_std", -0.001}};
  EXPECT_EQ(error_of(d).substr(0, 29), "/sensors/mocap/position_std: ");
}

TEST(SensorConfigTest, AnEstimatorWithoutItsSensorsAndSensorsWithoutAnEstimatorAreErrors) {
  EXPECT_EQ(error_of(json{{"estimator", {{"type", "ekf"}}}}).substr(0, 16), "/sensors/model: ");
  EXPECT_EQ(error_of(json{{"sensors", {{"model", "imu_gnss"}}}}).substr(0, 17), "/estimator/type: ");
  json d = ekf_on("imu_mocap");
  d["sensors"]["mag"] = {{"enabled", false}};
  EXPECT_EQ(error_of(d).substr(0, 22), "/sensors/mag/enabled: ");
  EXPECT_EQ(error_of(json{{"estimator", {{"type", "ukf"}}}}).substr(0, 17), "/estimator/type: ");
}

}  // namespace
}  // namespace octosim::config
