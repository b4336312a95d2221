#pragma once
/// Every controller parameter and its default, in one place (docs/model.md §7, §9).
/// The JSON layer (server/config) parses into and serializes from these structs; nothing
/// else states a default.

#include <array>
#include <optional>

#include "control/controller.hpp"

namespace octosim::control {

enum class ControllerType { it2_adaptive, t1_adaptive, smc, pid };
/// Whether a controller of this type reports s, F̂ and ĝ per axis (the adaptive ones), so its
/// telemetry rows carry those columns. Controller::has_estimates() answers the same of an instance.
constexpr bool has_estimates(ControllerType t) {
  return t == ControllerType::it2_adaptive || t == ControllerType::t1_adaptive;
}
enum class Fou { scaled, uncertain_sigma, uncertain_mean };  // §5 controller.fou
enum class TypeReduction { fast, km };                       // §5 controller.type_reduction
enum class Switching { sat, sign };                          // §9 controller.switching

/// The controller's own nominal model (controller.prior), Table 2 by default.
struct Prior {
  double mass = 1.6;   // [kg]
  double Ix = 4.2e-2;  // [kg m^2]
  double Iy = 4.2e-2;
  double Iz = 7.5e-2;
  double g = 9.81;  // [m/s^2]
};

/// Gains of one adaptive subsystem, (31)-(35) and the tuned defaults of §7.
struct AdaptiveAxisConfig {
  double c = 8.0;                                      // sliding surface slope [1/s]
  double eta = 1.5;                                    // hitting gain
  double beta = 0.5;                                   // T1 hitting FLC width, (8)-(13)
  std::array<double, 4> gamma = {100, 100, 0.2, 0.2};  // gamma1..gamma4, (32)-(35)
  std::array<double, 2> range = {3.0, 2.0};            // MF centres span [-r, r]: state, rate
  std::array<double, 2> theta_g_bounds = {2.0, 30.0};  // projection set of theta_g
  double theta_f_bound = 10.0;                         // |theta_F| <= M_F
  double theta_f_init = 0.0;                           // initial consequents of F_hat
  /// Initial consequents of g_hat; empty: derived from the prior (u3/m = g for x, y;
  /// 1/m for z; 1/Ix, 1/Iy, 1/Iz for the angles).
  std::optional<double> theta_g_init;
};

struct CommandFilterConfig {
  double wn = 20.0;  // [rad/s]
  double zeta = 0.9;
};

/// Tuned defaults per subsystem (the table of §7).
inline std::array<AdaptiveAxisConfig, kAxes> default_adaptive_axes() {
  AdaptiveAxisConfig xy;  // x, y: the struct defaults
  AdaptiveAxisConfig z{8.0, 16.0, 0.5, {5000, 5000, 0.01, 0.01}, {3.0, 2.0}, {0.2, 2.0}, 30.0, -9.81, {}};
  AdaptiveAxisConfig att{16.0, 24.0, 0.5, {800, 800, 5, 5}, {0.6, 3.0}, {5.0, 100.0}, 50.0, 0.0, {}};
  AdaptiveAxisConfig yaw{8.0, 8.0, 0.5, {500, 500, 2, 2}, {3.2, 3.0}, {3.0, 60.0}, 50.0, 0.0, {}};
  return {xy, xy, z, att, att, yaw};
}

struct AdaptiveConfig {
  Fou fou = Fou::scaled;
  double fou_delta = 0.2;
  TypeReduction type_reduction = TypeReduction::fast;
  bool cold_start = false;  // theta_F = 0, theta_g at its lower bound (§7)
  std::array<AdaptiveAxisConfig, kAxes> axes = default_adaptive_axes();
};

/// Classical sliding mode on the nominal model (§9).
struct SmcAxisConfig {
  double c = 8.0;     // surface slope [1/s]
  double k = 2.0;     // switching gain [units of the axis acceleration]
  double beta = 0.5;  // boundary layer of sat(s/beta)
};

/// z's k = 8 m/s² covers the paper's 1.5× mass step (0.5 g) plus the wind (88) (≤ 0.94 m/s²); the
/// boundary layers β are narrow enough that the steady error inside them, β d / (k c), stays
/// under 1 cm on `paper` (tuned there: x, y, z RMSE 4.0, 4.0, 6.9 mm).
inline std::array<SmcAxisConfig, kAxes> default_smc_axes() {
  return {SmcAxisConfig{5.0, 2.5, 0.15},  SmcAxisConfig{5.0, 2.5, 0.15},  SmcAxisConfig{6.0, 8.0, 0.1},
          SmcAxisConfig{16.0, 30.0, 0.5}, SmcAxisConfig{16.0, 30.0, 0.5}, SmcAxisConfig{8.0, 10.0, 0.5}};
}

struct SmcConfig {
  Switching switching = Switching::sat;
  std::array<SmcAxisConfig, kAxes> axes = default_smc_axes();
};

/// Cascaded PID (§9): position loops give accelerations, attitude loops angular accelerations.
struct PidAxisConfig {
  double kp = 0.0;
  double ki = 0.0;
  double kd = 0.0;
  double i_limit = 1.0;  // anti-windup bound on the integral term's contribution
};

/// Tuned on `hover` and `paper` (x, y, z RMSE under 1 cm through the wind and the mass step).
inline std::array<PidAxisConfig, kAxes> default_pid_axes() {
  return {PidAxisConfig{16.0, 10.0, 8.0, 3.0},   PidAxisConfig{16.0, 10.0, 8.0, 3.0},
          PidAxisConfig{64.0, 100.0, 16.0, 8.0}, PidAxisConfig{400.0, 0.0, 40.0, 5.0},
          PidAxisConfig{400.0, 0.0, 40.0, 5.0},  PidAxisConfig{36.0, 2.0, 12.0, 2.0}};
}

struct PidConfig {
  std::array<PidAxisConfig, kAxes> axes = default_pid_axes();
};

/// The flight stack between the measured state and the law (docs/model.md §11): what a real
/// flight controller does to its gyro and velocity estimates before its control law sees them,
/// and the boundary layer it flies instead of a hard switch. Off (the default) the law sees the
/// measurement untouched: the paper's idealised path, bit for bit. A cutoff or centre of 0
/// switches that one filter off; the other defaults are the settings tuned on `paper` with the
/// imu_mocap + ekf and imu_gnss + ekf suites (docs/model.md §11).
struct FlightStackConfig {
  bool enabled = false;
  double gyro_cutoff = 12.0;           // [Hz] 2nd-order Butterworth on φ̇, θ̇, ψ̇ (PX4 IMU_GYRO_CUTOFF)
  double gyro_notch_freq = 0.0;        // [Hz] notch on the same rates (PX4 IMU_GYRO_NF0_FRQ)
  double gyro_notch_bandwidth = 20.0;  // [Hz] its −3 dB width (PX4 IMU_GYRO_NF0_BW)
  double dterm_cutoff = 0.0;           // [Hz] second stage on the rates the law differentiates with
                                       // (PX4 IMU_DGYRO_CUTOFF, Betaflight dterm_lpf1)
  double yaw_cutoff = 5.0;             // [Hz] a further low-pass on ψ̇ alone (Betaflight yaw_lowpass_hz)
  double velocity_cutoff = 10.0;       // [Hz] 2nd-order Butterworth on ẋ, ẏ, ż
  /// [Hz] the translational disturbance observer's low-pass (docs/model.md §11); 0: off.
  double disturbance_cutoff = 0.0;
  double disturbance_limit = 4.9;  // [m/s²] bound on each axis of its estimate
  /// Φ = scale × β of each axis's hitting term (x, y, z, φ, θ, ψ); smc's sign(s) flies as sat(s/Φ).
  std::array<double, kAxes> boundary_scale = {1.0, 1.0, 1.0, 2.5, 2.5, 4.0};
};

/// The `controller` block of a run config.
struct ControllerConfig {
  ControllerType type = ControllerType::it2_adaptive;
  double tilt_max = 0.5;  // [rad], §7
  CommandFilterConfig command_filter;
  Prior prior;
  AdaptiveConfig adaptive;  // it2_adaptive and t1_adaptive (JSON: fou, ..., x, y, z, phi, theta, psi)
  SmcConfig smc;            // JSON: controller.smc
  PidConfig pid;            // JSON: controller.pid
  FlightStackConfig stack;  // JSON: controller.stack
};

}  // namespace octosim::control
