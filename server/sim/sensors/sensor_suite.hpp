#pragma once
/// A flight controller's sensors (`sensors.model` = `imu_gnss` or `imu_mocap`), read once per
/// control step from the plant's true state. Parameters and datasheet defaults:
/// sim/sensors/suite_config.hpp.
///
/// - IMU, every control step k: the mean body angular rate and the mean specific force over the
///   last control period [t_{k−1}, t_k] (what a delta-angle / delta-velocity IMU integrates):
///
///       ω_k = Log(R_{k−1}ᵀ R_k) / dt,          f_k = R_midᵀ ((v_k − v_{k−1}) / dt + g e_z)
///       R_mid = R_{k−1} Exp(ω_k dt / 2),      R = Rz(ψ) Ry(θ) Rx(φ) (the attitude of (47))
///
///   so that integrating noise-free samples reproduces the attitude exactly and the velocity to
///   O(dt²). Then ω_m = sat(ω + b_g + n_g), f_m = sat(f + b_a + n_a) per axis, with
///   n ~ N(0, density² / dt) (a white noise of the given density, averaged over dt), the biases
///   a random walk b_{k+1} = b_k + walk √dt N(0, 1) from a turn-on draw N(0, turn_on²).
/// - GNSS: position (σ horizontal, vertical) and velocity, sampled every 1/rate and delivered
///   `latency` later; motion capture: position alike; barometer: z + offset + noise, the offset a
///   random walk; magnetometer: the heading ψ (wrapped to (−π, π]) plus noise.
///
/// Every sensor draws from its own generator, seeded from the run's seed and a tag of its own, so
/// changing one sensor's rate leaves the others' noise as it was. Nothing here allocates after
/// construction.

#include <Eigen/Geometry>
#include <cstdint>
#include <random>
#include <vector>

#include "sim/sensors.hpp"
#include "sim/state.hpp"

namespace octosim::sim {

/// What the sensors delivered at one control step. The values hold the last delivery (sample and
/// hold); the `*_new` flags say which arrived at this step.
struct SensorReadings {
  Vec3 gyro = Vec3::Zero();   // [rad/s] body frame
  Vec3 accel = Vec3::Zero();  // [m/s²] specific force, body frame
  bool position_new = false;  // GNSS or motion capture
  Vec3 position = Vec3::Zero();
  bool velocity_new = false;  // GNSS only
  Vec3 velocity = Vec3::Zero();
  bool baro_new = false;
  double baro = 0.0;  // [m]
  bool mag_new = false;
  double heading = 0.0;  // [rad]
};

class SensorSuite {
 public:
  /// `g` is the gravity the accelerometer feels (the plant's). Throws std::invalid_argument for a
  /// model of `ideal` or a rate or latency that is not a whole number of control periods.
  SensorSuite(const SensorConfig& config, double dt_control, double g, std::uint64_t seed);

  /// The readings of control step `step` (called once per step, in order) from the true state.
  const SensorReadings& read(long long step, const RigidState& truth);
  const SensorReadings& last() const { return out_; }
  /// The position fix sampled at step 0, before it is delivered: the vehicle's fix on the pad.
  const Vec3& first_fix() const { return first_fix_; }

  bool has_gnss() const { return config_.model == SensorSuiteModel::imu_gnss; }
  /// The steps between position samples and from a sample to its delivery.
  int position_period_steps() const { return pos_period_; }
  int position_latency_steps() const { return pos_latency_; }
  /// The 1-σ noise of the position (x, y, z) and GNSS velocity measurements.
  Vec3 position_std() const { return pos_std_; }
  double velocity_std() const { return vel_std_; }

  // The sensors' true errors in the last readings (for the estimation metrics only).
  const Vec3& gyro_bias() const { return bg_used_; }
  const Vec3& accel_bias() const { return ba_used_; }
  double baro_offset() const { return baro_offset_used_; }

  /// Rotation of the ZYX Euler angles of (47): R = Rz(ψ) Ry(θ) Rx(φ).
  static Eigen::Quaterniond attitude(double phi, double theta, double psi);

 private:
  struct Pending {
    long long due;
    Vec3 position, velocity;
  };
  static int whole_steps(double seconds, double dt, const char* what);

  SensorConfig config_;
  double dt_, g_;
  std::mt19937_64 rng_imu_, rng_pos_, rng_baro_, rng_mag_;
  std::normal_distribution<double> n01_{0.0, 1.0};
  double gyro_sigma_, accel_sigma_;
  Vec3 bg_, ba_, bg_used_ = Vec3::Zero(), ba_used_ = Vec3::Zero();
  double baro_offset_ = 0.0, baro_offset_used_ = 0.0;
  int pos_period_ = 1, pos_latency_ = 0, baro_period_ = 1, mag_period_ = 1;
  Vec3 pos_std_ = Vec3::Zero();
  double vel_std_ = 0.0;
  std::vector<Pending> ring_;  // sized once: the samples in flight
  std::size_t ring_head_ = 0, ring_size_ = 0;
  bool have_prev_ = false;
  RigidState prev_;
  Vec3 first_fix_ = Vec3::Zero();
  SensorReadings out_;
};

}  // namespace octosim::sim
