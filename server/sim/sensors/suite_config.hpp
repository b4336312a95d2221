#pragma once
/// The realistic sensor suites (`sensors.model` = `imu_gnss` or `imu_mocap`): their parameters and
/// every default, in one place. The `ideal` model (today's per-state noise, sim/sensors.hpp) is
/// the default and ignores all of this.
///
/// Defaults, from these datasheets (figures as typical values; a 1-σ figure is derived where the
/// sheet gives a CEP or R50):
///
/// - IMU, Bosch Sensortec BMI088 (BST-BMI088-DS001), the IMU of many PX4 flight controllers:
///   gyroscope noise density 0.014 °/s/√Hz (2.443e-4 rad/s/√Hz), zero-rate offset ±1 °/s,
///   bias stability 2 °/h, range up to ±2000 °/s; accelerometer noise density 175 µg/√Hz
///   (1.716e-3 m/s²/√Hz), zero-g offset ±20 mg, range ±24 g. The sheet gives no random walk of
///   the bias: we take one that moves the gyroscope bias by about its 2 °/h stability over a
///   two-minute flight (1e-6 rad/s/√s) and the accelerometer's by about 1 mg (1e-4 m/s²/√s).
///   The turn-on biases are drawn once per run, N(0, σ²) per axis, with σ the residual a flight
///   controller leaves after its at-rest calibration (our [choice]: 0.1 °/s and 2 mg, a tenth of
///   the sheet's offsets, which are the uncalibrated spread).
/// - GNSS, u-blox ZED-F9P (UBX-17051259): RTK horizontal 0.01 m + 1 ppm CEP (σ = 0.01 / 1.1774 =
///   8.5 mm per horizontal axis), vertical 0.01 m + 1 ppm R50 (σ = 0.01 / 0.6745 = 14.8 mm),
///   velocity 0.05 m/s, navigation rate up to 20 Hz in RTK (default 10 Hz). Without corrections
///   (`gnss_grade: "standard"`): 1.5 m CEP (σ = 1.27 m), vertical taken as twice that (2.5 m σ,
///   not a datasheet figure). Latency 50 ms (our [choice]: the sheet gives none; the estimator
///   knows it, as PX4's EKF2_GPS_DELAY tells EKF2).
/// - Motion capture, OptiTrack Prime^x / Vicon Vantage: both quote sub-millimetre 3-D accuracy
///   (OptiTrack ±0.20 mm typical): σ = 0.2 mm per axis at 100 Hz, 5 ms latency.
/// - Barometer, Bosch BMP388 (BST-BMP388-DS001): relative accuracy ±0.08 hPa (±0.66 m),
///   temperature coefficient of offset ±0.75 Pa/K (±6.2 cm/K). White noise σ = 5 cm (the
///   sheet's RMS noise at high oversampling is a few Pa-hundredths; propeller wash dominates in
///   flight), drift a random walk of 5 mm/√s (≈ 6 cm, one kelvin, over two minutes), 50 Hz.
/// - Magnetometer, Bosch BMM150 (BST-BMM150-DS001): RMS noise 0.3 µT (x, y, regular preset) over
///   an Earth horizontal field of ~20 µT: heading σ = 0.015 rad, 50 Hz.

#include <optional>

namespace octosim::sim {

enum class SensorSuiteModel { ideal, imu_gnss, imu_mocap };  // sensors.model
enum class GnssGrade { rtk, standard };                      // sensors.gnss_grade

/// Gyroscope and accelerometer, sampled every control step; per axis, identical axes.
struct ImuConfig {
  double gyro_noise_density = 2.443e-4;   // [rad/s/√Hz] white noise: σ = density / √dt
  double gyro_bias_walk = 1e-6;           // [rad/s/√s] bias random walk: σ(Δb) = walk √dt
  double gyro_turn_on_bias = 1.745e-3;    // [rad/s] σ of the bias drawn at turn-on
  double gyro_range = 34.91;              // [rad/s] saturation (±2000 °/s)
  double accel_noise_density = 1.716e-3;  // [m/s²/√Hz]
  double accel_bias_walk = 1e-4;          // [m/s²/√s]
  double accel_turn_on_bias = 0.0196;     // [m/s²] (2 mg)
  double accel_range = 235.4;             // [m/s²] (±24 g)
};

/// 1-σ figures of a GNSS grade (per axis).
struct GnssFigures {
  double horizontal_std;  // [m]
  double vertical_std;    // [m]
  double velocity_std;    // [m/s]
};
constexpr GnssFigures gnss_figures(GnssGrade g) {
  return g == GnssGrade::rtk ? GnssFigures{0.0085, 0.0148, 0.05} : GnssFigures{1.27, 2.5, 0.05};
}

struct GnssConfig {
  double rate = 10.0;     // [Hz]; its period a whole number of control periods
  double latency = 0.05;  // [s]; a whole number of control periods
  // null: the grade's figure (gnss_figures)
  std::optional<double> horizontal_std, vertical_std, velocity_std;
  GnssFigures figures(GnssGrade g) const {
    const GnssFigures d = gnss_figures(g);
    return {horizontal_std.value_or(d.horizontal_std), vertical_std.value_or(d.vertical_std),
            velocity_std.value_or(d.velocity_std)};
  }
};

struct MocapConfig {
  double rate = 100.0;         // [Hz]
  double latency = 0.005;      // [s]
  double position_std = 2e-4;  // [m] per axis
};

struct BaroConfig {
  bool enabled = true;
  double rate = 50.0;       // [Hz]
  double noise_std = 0.05;  // [m]
  double drift = 0.005;     // [m/√s] random walk of the offset
};

struct MagConfig {
  bool enabled = true;
  double rate = 50.0;          // [Hz]
  double heading_std = 0.015;  // [rad]
};

}  // namespace octosim::sim
