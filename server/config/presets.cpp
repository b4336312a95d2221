#include "config/presets.hpp"

namespace octosim::config {

namespace {

RunConfig paper_nominal() {
  RunConfig c;  // the struct defaults are the paper's test without disturbances
  c.scenario = "paper_nominal";
  return c;
}

RunConfig paper() {
  RunConfig c = paper_nominal();
  c.scenario = "paper";
  c.disturbances.wind = sim::WindModel::paper;
  c.disturbances.torque = sim::TorqueModel::paper;
  c.variations = {{60.0, 1.5, 1.75}};
  return c;
}

RunConfig hover() {
  RunConfig c;
  c.scenario = "hover";
  c.duration = 20.0;
  c.reference.type = sim::ReferenceType::hover;
  c.reference.target = {0.0, 0.0, 1.5, 0.0};
  c.disturbances.wind = sim::WindModel::constant;
  c.disturbances.wind_accel = {0.0, 0.3, 0.0};
  c.disturbances.wind_start = 5.0;
  c.disturbances.gusts = {{10.0, 1.0, {0.5, 0.0, 0.0}}};
  return c;
}

RunConfig helix() {
  RunConfig c;
  c.scenario = "helix";
  c.duration = 60.0;
  c.reference.type = sim::ReferenceType::helix;
  return c;
}

RunConfig figure8() {
  RunConfig c;
  c.scenario = "figure8";
  c.duration = 60.0;
  c.reference.type = sim::ReferenceType::figure8;
  c.reference.radius = 1.5;
  c.reference.width = 1.0;
  return c;
}

RunConfig rotor_failure() {
  RunConfig c = paper_nominal();
  c.scenario = "rotor_failure";
  c.duration = 60.0;
  c.faults = {{30.0, 3, 0.0, true}};
  return c;
}

/// rotor_failure flown on a flight controller's sensors, the allocator not told: fault detection
/// finds the lost rotor. Motion capture (imu_mocap), so that the estimate is as good as the truth
/// (README: 0.14 mm) and what the flight shows is the detector's doing, not the GNSS noise's.
RunConfig sensor_fusion() {
  RunConfig c = rotor_failure();
  c.scenario = "sensor_fusion";
  c.sensors.model = sim::SensorSuiteModel::imu_mocap;
  c.estimator.type = estimation::EstimatorType::ekf;
  c.faults = {{30.0, 3, 0.0, false}};
  c.fdi.enabled = true;
  return c;
}

}  // namespace

const std::vector<PresetInfo>& preset_list() {
  static const std::vector<PresetInfo> list = {
      {"hover",
       "take off to 1.5 m and hold it through a 0.3 m/s² side wind from 5 s and a 1 s gust at 10 s; 20 s"},
      {"paper_nominal", "the paper's test 1: steps in z, x, y, ψ, no disturbance, no variation; 120 s"},
      {"paper", "the paper's test 2: wind and torque of (88), +50 % mass and +75 % inertia at 60 s; 120 s"},
      {"helix", "a rising helix of radius 1 m; 60 s"},
      {"figure8", "a figure-eight at 1.5 m; 60 s"},
      {"rotor_failure", "the paper's references, rotor 3 lost at 30 s, allocator informed; 60 s"},
      {"sensor_fusion",
       "rotor_failure on IMU + motion capture and the EKF, the allocator not informed: fault detection finds "
       "rotor 3; 60 s"},
  };
  return list;
}

std::optional<RunConfig> preset(std::string_view name) {
  if (name == "hover") return hover();
  if (name == "paper_nominal") return paper_nominal();
  if (name == "paper") return paper();
  if (name == "helix") return helix();
  if (name == "figure8") return figure8();
  if (name == "rotor_failure") return rotor_failure();
  if (name == "sensor_fusion") return sensor_fusion();
  return std::nullopt;
}

}  // namespace octosim::config
