#include "config/presets.hpp"

#include <cmath>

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

/// The `realistic` family: the vehicle of Table 2 on motors as they are (docs/model.md §3,
/// "rotor-speed model"), flown on a flight controller's sensors and the EKF.
///   - thrust from speed, F = b Ω², b the plant's K_p;
///   - top speed Ω_max = √(thrust_max / b) (448 rad/s for 6 N), so the motor's limit is the
///     allocator's; idle Ω_min = 15 % of it (0.135 N), the armed-spin floor of a multirotor
///     firmware (ArduPilot's MOT_SPIN_MIN default, 0.15 of the throttle range);
///   - a first-order lag of Ω with τ = 0.03 s, within the 0.02-0.05 s measured for motors and
///     propellers of this ~1.6 kg class;
///   - |dΩ/dt| ≤ 5000 rad/s²: what a peak motor torque of about 0.14 N m gives on the rotor
///     inertia J_H = 2.84e-5 kg m² of the plant;
///   - an ESC updated at 400 Hz (PX4's default PWM_MAIN_RATE), the plant stepped at 0.5 ms so
///     that each ESC tick (2.5 ms) falls on a plant step.
RunConfig realistic_vehicle(RunConfig c) {
  sim::PlantParams& p = c.plant;
  p.rotor_model = sim::RotorModel::speed;
  p.omega_max = std::sqrt(p.thrust_max / p.lift);
  p.omega_min = 0.15 * p.omega_max;
  p.rotor_tau = 0.03;
  p.omega_rate_max = 5000.0;
  p.esc_rate_hz = 400.0;
  c.dt_plant = 0.0005;
  c.sensors.model = sim::SensorSuiteModel::imu_mocap;
  c.estimator.type = estimation::EstimatorType::ekf;
  return c;
}

/// The flight stack on motors with lag (docs/model.md §11). Each 2nd-order Butterworth low-pass
/// delays by about 0.225 / f_c (19 ms at the 12 Hz gyro default, 45 ms more on ψ̇ at 5 Hz, 22 ms
/// on the velocities at 10 Hz); on top of the motors' 30 ms lag that is more than the attitude
/// loops' phase margin, and the stack at its defaults diverged (tilt at 16.7 s). Here the
/// predictor smooths the EKF's corrections (it adds no lag to the vehicle's own motion), the
/// gyro low-pass moves to 40 Hz (5.6 ms) and the yaw and velocity low-passes are off: the motors'
/// own lag filters what the law commands above their 5.3 Hz corner.
void realistic_flight_stack(RunConfig& c) {
  estimated_flight_stack(c);
  // The motors' lag prefers the stack's default roll and pitch boundary layers and τ 0.75 s on the
  // velocity corrections: with estimated_flight_stack's 4 and 0.3 s the applied chattering of
  // realistic_paper rises from 6.9e-4 to 7.6e-4 N.
  c.controller.stack.boundary_scale[3] = c.controller.stack.boundary_scale[4] = 2.5;
  c.estimator.output.velocity = 0.75;
  c.controller.stack.gyro_cutoff = 40.0;
  c.controller.stack.yaw_cutoff = 0.0;
  c.controller.stack.velocity_cutoff = 0.0;
}

RunConfig realistic_hover() {
  RunConfig c = realistic_vehicle(hover());
  c.scenario = "realistic_hover";
  realistic_flight_stack(c);
  return c;
}

RunConfig realistic_paper() {
  RunConfig c = realistic_vehicle(paper());
  c.scenario = "realistic_paper";
  realistic_flight_stack(c);
  return c;
}

}  // namespace

void estimated_flight_stack(RunConfig& c) {
  c.controller.stack.enabled = true;
  c.controller.stack.velocity_cutoff = 18.0;
  c.controller.stack.yaw_cutoff = 5.5;
  // Wider roll and pitch boundary layers and quicker velocity corrections: −4 % commanded
  // chattering on motion capture, seeds 1-3, with no position RMSE worse (docs/model.md §11).
  c.controller.stack.boundary_scale[3] = c.controller.stack.boundary_scale[4] = 4.0;
  c.estimator.output = {0.75, 0.3, 0.5};
  // A softer yaw surface (c 2 instead of 8). A yaw torque is made by thrust differences through
  // the drag-to-lift ratio, so the yaw loop's rate gain (c + η/Φ) turns gyro noise into about 20
  // times the rotor motion roll's does: −24 % commanded chattering on motion capture, seeds 1-3,
  // at the same position RMSE (docs/model.md §11). Real flight controllers keep yaw soft for the
  // same reason (PX4: MC_YAW_P 2.8 against MC_ROLL_P 6.5).
  c.controller.adaptive.axes[control::idx(control::Axis::psi)].c = 2.0;
  // The disturbance observer at 2 Hz rejects the wind of (88) by what the accelerometer shows
  // instead of by the adaptive F̂'s integral: x RMSE 1.72 → 1.06 mm, max error 18.0 → 11.7 mm on
  // motion capture, seed 1, at 4.9e-4 N (docs/model.md §11).
  c.controller.stack.disturbance_cutoff = 2.0;
  if (c.sensors.model == sim::SensorSuiteModel::imu_gnss) {
    // RTK's 10 Hz fixes leave the estimate 4 mm off and step it at each: a slower position loop
    // (c 6 on x and y) and a slower observer (1.5 Hz) turn less of that into thrust, which leaves
    // room to let the position corrections through quicker (τ 0.3 s): 4.8-5.3e-4 N commanded on
    // seeds 1-5 at x RMSE 6.2-7.2 mm (docs/model.md §11).
    c.controller.adaptive.axes[control::idx(control::Axis::x)].c = 6.0;
    c.controller.adaptive.axes[control::idx(control::Axis::y)].c = 6.0;
    c.controller.stack.disturbance_cutoff = 1.5;
    c.estimator.output.position = 0.3;
  }
}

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
      {"realistic_hover",
       "hover on real motors (rotor speed with lag, idle and top speed, rate limit, 400 Hz ESC), IMU + "
       "motion "
       "capture and the EKF; 20 s"},
      {"realistic_paper",
       "the paper's test 2 on real motors (rotor speed with lag, idle and top speed, rate limit, 400 Hz "
       "ESC), "
       "IMU + motion capture and the EKF; 120 s"},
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
  if (name == "realistic_hover") return realistic_hover();
  if (name == "realistic_paper") return realistic_paper();
  return std::nullopt;
}

}  // namespace octosim::config
