#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "config/presets.hpp"
#include "config/run_config_json.hpp"
#include "config_test_util.hpp"

namespace octosim::config {
namespace {

using nlohmann::json;

using testing::error_of;

json fdi_on() {
  return json{
      {"sensors", {{"model", "imu_mocap"}}}, {"estimator", {{"type", "ekf"}}}, {"fdi", {{"enabled", true}}}};
}

TEST(FdiConfigTest, OffByDefaultAndEchoedWithItsDefaults) {
  const ParseResult r = parse_run_config(json::object());
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r.config->fdi.enabled);
  const json echo = to_json(*r.config);
  EXPECT_EQ(echo["fdi"]["enabled"], false);
  EXPECT_DOUBLE_EQ(echo["fdi"]["threshold"].get<double>(), estimation::FdiConfig{}.threshold);
  EXPECT_EQ(echo["fdi"]["motor_tau_prior"].get<double>(), 0.0);  // no lag model unless asked
  EXPECT_EQ(error_of(fdi_on()), "ok");
}

TEST(FdiConfigTest, FdiNeedsTheEkf) {
  const std::string e = error_of(json{{"fdi", {{"enabled", true}}}});
  EXPECT_EQ(e.substr(0, 14), "/fdi/enabled: ");
  EXPECT_NE(e.find("ekf"), std::string::npos) << e;
  // Disabled, the block asks for nothing.
  EXPECT_EQ(error_of(json{{"fdi", {{"enabled", false}, {"threshold", 2.0}}}}), "ok");
}

TEST(FdiConfigTest, BadParametersNameTheirField) {
  json d = fdi_on();
  d["fdi"]["threshold"] = -1;
  EXPECT_EQ(error_of(d), "/fdi/threshold: must be in (0, 10000] rad/s^2, got -1 rad/s^2");
  d = fdi_on();
  d["fdi"]["bandwidth"] = 0;
  EXPECT_EQ(error_of(d).substr(0, 16), "/fdi/bandwidth: ");
  d["fdi"]["bandwidth"] = 1500;  // × 1 ms > 1
  EXPECT_EQ(error_of(d).substr(0, 16), "/fdi/bandwidth: ");
  d = fdi_on();
  d["fdi"]["min_explained"] = 0;
  EXPECT_EQ(error_of(d).substr(0, 20), "/fdi/min_explained: ");
  d = fdi_on();
  d["fdi"]["persistence"] = -0.01;
  EXPECT_EQ(error_of(d).substr(0, 18), "/fdi/persistence: ");
  d = fdi_on();
  d["fdi"]["motor_tau_prior"] = -0.03;
  EXPECT_EQ(error_of(d), "/fdi/motor_tau_prior: must be in [0, 10] s, got -0.03 s");
  d = fdi_on();
  d["fdi"]["trheshold"] = 2;
  EXPECT_EQ(error_of(d), "/fdi/trheshold: unknown field");
}

TEST(FdiConfigTest, TheSensorFusionPresetFindsRotorThreeByItself) {
  const auto c = preset("sensor_fusion");
  ASSERT_TRUE(c);
  EXPECT_EQ(c->sensors.model, sim::SensorSuiteModel::imu_mocap);
  EXPECT_EQ(c->estimator.type, estimation::EstimatorType::ekf);
  EXPECT_TRUE(c->fdi.enabled);
  ASSERT_EQ(c->faults.size(), 1u);
  EXPECT_EQ(c->faults[0].rotor, 3);
  EXPECT_FALSE(c->faults[0].known_to_allocator);
  EXPECT_DOUBLE_EQ(c->duration, 60.0);
  EXPECT_EQ(error_of(json{{"scenario", "sensor_fusion"}}), "ok");
}

}  // namespace
}  // namespace octosim::config
