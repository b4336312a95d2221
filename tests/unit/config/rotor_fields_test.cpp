// The rotor-speed model's fields (plant.rotor_model, rotor_tau, omega_min, omega_max,
// omega_rate_max) and the ESC rate: off by default and in the paper's presets, a clear error
// naming the field when one is set that its model does not have, and the realistic presets valid.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "config/presets.hpp"
#include "config/run_config_json.hpp"

namespace octosim::config {
namespace {

using nlohmann::json;

std::vector<FieldError> errors_of(const json& plant) {
  return parse_run_config(json{{"plant", plant}}).errors;
}

bool has_error(const std::vector<FieldError>& errors, const std::string& pointer, const std::string& part) {
  for (const FieldError& e : errors)
    if (e.pointer == pointer && e.detail.find(part) != std::string::npos) return true;
  return false;
}

TEST(RotorFieldsTest, OffByDefaultAndInThePapersPresets) {
  for (const PresetInfo& info : preset_list()) {
    const RunConfig c = *preset(info.name);
    if (std::string(info.name).rfind("realistic_", 0) == 0) continue;
    EXPECT_EQ(c.plant.rotor_model, sim::RotorModel::thrust) << info.name;
    EXPECT_EQ(c.plant.rotor_tau, 0.0) << info.name;
    EXPECT_EQ(c.plant.omega_min, 0.0) << info.name;
    EXPECT_EQ(c.plant.omega_max, 0.0) << info.name;
    EXPECT_EQ(c.plant.omega_rate_max, 0.0) << info.name;
    EXPECT_EQ(c.plant.esc_rate_hz, 0.0) << info.name;
    EXPECT_EQ(c.dt_plant, 0.001) << info.name;
  }
}

TEST(RotorFieldsTest, TheRealisticPresetsAreValidAndFlyTheSpeedModel) {
  for (const char* name : {"realistic_hover", "realistic_paper"}) {
    const RunConfig c = *preset(name);
    const ParseResult r = parse_run_config(json{{"scenario", name}});
    ASSERT_TRUE(r.ok()) << name << ": " << (r.errors.empty() ? "" : r.errors[0].message());
    EXPECT_EQ(c.plant.rotor_model, sim::RotorModel::speed);
    EXPECT_DOUBLE_EQ(c.plant.lift * c.plant.omega_max * c.plant.omega_max, c.plant.thrust_max);
    EXPECT_GT(c.plant.omega_min, 0.0);
    EXPECT_GT(c.plant.rotor_tau, 0.0);
    // Each ESC tick falls on a plant step.
    const double steps = 1.0 / (c.plant.esc_rate_hz * c.dt_plant);
    EXPECT_NEAR(steps, std::round(steps), 1e-9) << name;
    EXPECT_EQ(c.estimator.type, estimation::EstimatorType::ekf);
  }
}

TEST(RotorFieldsTest, SpeedFieldsNeedTheSpeedModel) {
  for (const char* key : {"rotor_tau", "omega_min", "omega_max", "omega_rate_max"}) {
    const auto e = errors_of(json{{key, 0.02}});
    EXPECT_TRUE(has_error(e, std::string("/plant/") + key, "needs plant.rotor_model \"speed\"")) << key;
  }
  EXPECT_TRUE(errors_of(json{{"esc_rate_hz", 400.0}}).empty());  // the ESC works in either model
}

TEST(RotorFieldsTest, TheSpeedModelExcludesTheThrustLag) {
  EXPECT_TRUE(has_error(errors_of(json{{"rotor_model", "speed"}, {"motor_tau", 0.03}}), "/plant/motor_tau",
                        "plant.rotor_tau"));
}

TEST(RotorFieldsTest, ARateLimitNeedsALag) {
  EXPECT_TRUE(has_error(errors_of(json{{"rotor_model", "speed"}, {"omega_rate_max", 5000.0}}),
                        "/plant/omega_rate_max", "got 5000 rad/s²"));
  EXPECT_TRUE(
      errors_of(json{{"rotor_model", "speed"}, {"omega_rate_max", 5000.0}, {"rotor_tau", 0.03}}).empty());
}

TEST(RotorFieldsTest, IdleMustNotExceedTopSpeed) {
  EXPECT_TRUE(has_error(errors_of(json{{"rotor_model", "speed"}, {"omega_min", 500.0}, {"omega_max", 400.0}}),
                        "/plant/omega_min", "must be <= omega_max (400 rad/s), got 500 rad/s"));
}

TEST(RotorFieldsTest, AnUnknownRotorModelIsAnError) {
  EXPECT_FALSE(errors_of(json{{"rotor_model", "rpm"}}).empty());
}

}  // namespace
}  // namespace octosim::config
