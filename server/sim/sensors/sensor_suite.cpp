#include "sim/sensors/sensor_suite.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace octosim::sim {

namespace {

// Stream tags that keep each sensor's noise apart from the others', from the ideal model's (the
// seed as it is) and from the turbulence's ("Dry"): "Imu", "Pos", "Bar", "Mag" in ASCII.
constexpr std::uint32_t kImuTag = 0x496d75u, kPosTag = 0x506f73u, kBaroTag = 0x426172u, kMagTag = 0x4d6167u;

void seed_stream(std::mt19937_64& rng, std::uint64_t seed, std::uint32_t tag) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32), tag};
  rng.seed(seq);
}

double wrap_pi(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

Vec3 clamp(const Vec3& v, double range) {
  return v.cwiseMax(-range).cwiseMin(range);
}

}  // namespace

Eigen::Quaterniond SensorSuite::attitude(double phi, double theta, double psi) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(psi, Vec3::UnitZ()) * Eigen::AngleAxisd(theta, Vec3::UnitY()) *
                            Eigen::AngleAxisd(phi, Vec3::UnitX()));
}

int SensorSuite::whole_steps(double seconds, double dt, const char* what) {
  const double r = seconds / dt;
  if (!(r >= 0.0) || std::abs(r - std::round(r)) > 1e-9 * std::max(1.0, r))
    throw std::invalid_argument(std::string(what) + " must be a whole number of control periods");
  return static_cast<int>(std::llround(r));
}

SensorSuite::SensorSuite(const SensorConfig& config, double dt_control, double g, std::uint64_t seed)
    : config_(config), dt_(dt_control), g_(g) {
  if (config.model == SensorSuiteModel::ideal)
    throw std::invalid_argument("the ideal sensors are sim::SensorModel, not a suite");
  seed_stream(rng_imu_, seed, kImuTag);
  seed_stream(rng_pos_, seed, kPosTag);
  seed_stream(rng_baro_, seed, kBaroTag);
  seed_stream(rng_mag_, seed, kMagTag);
  const ImuConfig& imu = config.imu;
  gyro_sigma_ = imu.gyro_noise_density / std::sqrt(dt_);
  accel_sigma_ = imu.accel_noise_density / std::sqrt(dt_);
  for (int i = 0; i < 3; ++i) bg_[i] = imu.gyro_turn_on_bias * n01_(rng_imu_);
  for (int i = 0; i < 3; ++i) ba_[i] = imu.accel_turn_on_bias * n01_(rng_imu_);
  if (has_gnss()) {
    const GnssFigures f = config.gnss.figures(config.gnss_grade);
    pos_period_ = whole_steps(1.0 / config.gnss.rate, dt_, "sensors.gnss.rate");
    pos_latency_ = whole_steps(config.gnss.latency, dt_, "sensors.gnss.latency");
    pos_std_ = Vec3(f.horizontal_std, f.horizontal_std, f.vertical_std);
    vel_std_ = f.velocity_std;
  } else {
    pos_period_ = whole_steps(1.0 / config.mocap.rate, dt_, "sensors.mocap.rate");
    pos_latency_ = whole_steps(config.mocap.latency, dt_, "sensors.mocap.latency");
    pos_std_ = Vec3::Constant(config.mocap.position_std);
  }
  baro_period_ = whole_steps(1.0 / config.baro.rate, dt_, "sensors.baro.rate");
  mag_period_ = whole_steps(1.0 / config.mag.rate, dt_, "sensors.mag.rate");
  if (pos_period_ < 1 || baro_period_ < 1 || mag_period_ < 1)
    throw std::invalid_argument("a sensor rate is above the control rate");
  ring_.resize(static_cast<std::size_t>(pos_latency_ / pos_period_ + 2));
}

const SensorReadings& SensorSuite::read(long long step, const RigidState& truth) {
  if (!have_prev_) {
    prev_ = truth;  // at rest before the first step
    have_prev_ = true;
  }
  // IMU: the means over the last control period (see the header).
  const Eigen::Quaterniond q0 = attitude(prev_[kPhi], prev_[kTheta], prev_[kPsi]);
  const Eigen::Quaterniond q1 = attitude(truth[kPhi], truth[kTheta], truth[kPsi]);
  const Eigen::AngleAxisd delta(q0.conjugate() * q1);
  const Vec3 rotvec = delta.angle() * delta.axis();
  const Vec3 omega = rotvec / dt_;
  const Eigen::Quaterniond q_mid =
      q0 * Eigen::Quaterniond(Eigen::AngleAxisd(0.5 * delta.angle(), delta.axis()));
  const Vec3 dv(truth[kDx] - prev_[kDx], truth[kDy] - prev_[kDy], truth[kDz] - prev_[kDz]);
  const Vec3 f = q_mid.conjugate() * (dv / dt_ + Vec3(0.0, 0.0, g_));
  prev_ = truth;

  Vec3 ng, na;
  for (int i = 0; i < 3; ++i) ng[i] = n01_(rng_imu_);
  for (int i = 0; i < 3; ++i) na[i] = n01_(rng_imu_);
  bg_used_ = bg_;
  ba_used_ = ba_;
  out_.gyro = clamp(omega + bg_ + gyro_sigma_ * ng, config_.imu.gyro_range);
  out_.accel = clamp(f + ba_ + accel_sigma_ * na, config_.imu.accel_range);
  const double sq = std::sqrt(dt_);
  for (int i = 0; i < 3; ++i) bg_[i] += config_.imu.gyro_bias_walk * sq * n01_(rng_imu_);
  for (int i = 0; i < 3; ++i) ba_[i] += config_.imu.accel_bias_walk * sq * n01_(rng_imu_);

  // Position (and GNSS velocity): sampled now, delivered `latency` later.
  if (step % pos_period_ == 0) {
    Pending p{step + pos_latency_, Vec3(truth[kX], truth[kY], truth[kZ]),
              Vec3(truth[kDx], truth[kDy], truth[kDz])};
    for (int i = 0; i < 3; ++i) p.position[i] += pos_std_[i] * n01_(rng_pos_);
    if (has_gnss())
      for (int i = 0; i < 3; ++i) p.velocity[i] += vel_std_ * n01_(rng_pos_);
    if (step == 0) first_fix_ = p.position;
    ring_[(ring_head_ + ring_size_) % ring_.size()] = p;
    ++ring_size_;
  }
  out_.position_new = out_.velocity_new = false;
  if (ring_size_ > 0 && ring_[ring_head_].due <= step) {
    const Pending& p = ring_[ring_head_];
    out_.position = p.position;
    out_.position_new = true;
    if (has_gnss()) {
      out_.velocity = p.velocity;
      out_.velocity_new = true;
    }
    ring_head_ = (ring_head_ + 1) % ring_.size();
    --ring_size_;
  }

  out_.baro_new = config_.baro.enabled && step % baro_period_ == 0;
  if (out_.baro_new) {
    baro_offset_used_ = baro_offset_;
    out_.baro = truth[kZ] + baro_offset_ + config_.baro.noise_std * n01_(rng_baro_);
    baro_offset_ += config_.baro.drift * std::sqrt(baro_period_ * dt_) * n01_(rng_baro_);
  }
  out_.mag_new = config_.mag.enabled && step % mag_period_ == 0;
  if (out_.mag_new) out_.heading = wrap_pi(truth[kPsi] + config_.mag.heading_std * n01_(rng_mag_));
  return out_;
}

}  // namespace octosim::sim
