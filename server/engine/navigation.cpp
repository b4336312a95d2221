#include "engine/navigation.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace octosim::engine {

namespace {

using estimation::ErrorStateKf;
using estimation::kBa;
using estimation::kBb;
using estimation::kBg;
using estimation::kP;
using estimation::kTheta;
using estimation::kV;

// The least noise the filter assumes of each sensor, whatever its datasheet says. A filter told
// that a sensor is perfect (a student's "what if the GNSS had no noise?") takes its covariance to
// zero and then below it in rounding, and flies into the ground on a non-positive P; PX4's EKF2
// bounds its noise parameters from below for the same reason. Every floor is under the figures
// of the suites' defaults, so flights on those are untouched.
constexpr double kMinGyroNoise = 1e-5;      // [rad/s/√Hz]
constexpr double kMinAccelNoise = 1e-4;     // [m/s²/√Hz]
constexpr double kMinGyroBiasWalk = 1e-8;   // [rad/s/√s]
constexpr double kMinAccelBiasWalk = 1e-6;  // [m/s²/√s]
constexpr double kMinBaroDrift = 1e-5;      // [m/√s]
constexpr double kMinPositionStd = 1e-4;    // [m]
constexpr double kMinVelocityStd = 1e-4;    // [m/s]
constexpr double kMinHeadingStd = 1e-4;     // [rad]

estimation::EskfNoise filter_noise(const config::RunConfig& c, int max_delay) {
  estimation::EskfNoise n;
  n.gyro_noise_density = std::max(c.sensors.imu.gyro_noise_density, kMinGyroNoise);
  n.accel_noise_density = std::max(c.sensors.imu.accel_noise_density, kMinAccelNoise);
  n.gyro_bias_walk = std::max(c.sensors.imu.gyro_bias_walk, kMinGyroBiasWalk);
  n.accel_bias_walk = std::max(c.sensors.imu.accel_bias_walk, kMinAccelBiasWalk);
  n.baro_drift = std::max(c.sensors.baro.drift, kMinBaroDrift);
  n.g = c.plant.g;  // the local gravity, which a flight controller is given
  n.max_delay_steps = max_delay;
  return n;
}

}  // namespace

std::array<double, 2> chi_square_95(double k) {
  constexpr double z = 1.959963984540054;
  const double a = 2.0 / (9.0 * k);
  const double lo = 1.0 - a - z * std::sqrt(a), hi = 1.0 - a + z * std::sqrt(a);
  return {k * lo * lo * lo, k * hi * hi * hi};
}

Navigation::Navigation(const config::RunConfig& c)
    : dt_(c.dt_control), ideal_(c.sensors, c.dt_control, c.seed), sensors_(c.sensors), g_(c.plant.g) {
  if (c.estimator.type == estimation::EstimatorType::none) return;
  suite_.emplace(c.sensors, c.dt_control, c.plant.g, c.seed);
  position_std_ = suite_->position_std().cwiseMax(kMinPositionStd);
  velocity_std_ = std::max(suite_->velocity_std(), kMinVelocityStd);
  baro_std_ = std::max(c.sensors.baro.noise_std, kMinPositionStd);
  heading_std_ = std::max(c.sensors.mag.heading_std, kMinHeadingStd);
  kf_ = std::make_unique<ErrorStateKf>(filter_noise(c, suite_->position_latency_steps()));
  nees_every_ = std::max<long long>(1, std::llround(1.0 / c.dt_control));
  const estimation::OutputTaus& o = c.estimator.output;
  if (o.position != 0.0 || o.velocity != 0.0 || o.attitude != 0.0) output_.emplace(o, c.dt_control);
}

void Navigation::initialize(const sim::SensorReadings& r) {
  const sim::ImuConfig& imu = sensors_.imu;
  estimation::NavState x0;
  const double phi = std::atan2(r.accel.y(), r.accel.z());
  const double theta = std::atan2(-r.accel.x(), std::hypot(r.accel.y(), r.accel.z()));
  x0.q = sim::SensorSuite::attitude(phi, theta, sensors_.mag.enabled ? r.heading : 0.0);
  x0.p = suite_->first_fix();
  estimation::Covariance p0 = estimation::Covariance::Zero();
  const sim::Vec3 ps = position_std_;
  for (int i = 0; i < 3; ++i) p0(kP + i, kP + i) = ps[i] * ps[i];
  for (int i = 0; i < 3; ++i) p0(kV + i, kV + i) = 1e-4;  // at rest: (1 cm/s)²
  const double sb2 = imu.accel_turn_on_bias * imu.accel_turn_on_bias;
  const double sn2 = imu.accel_noise_density * imu.accel_noise_density / dt_;
  // Levelling: δθ_x = −(b_ay + n_y)/g, δθ_y = (b_ax + n_x)/g (the error takes q = q̂ Exp(δθ)).
  p0(kTheta, kTheta) = p0(kTheta + 1, kTheta + 1) = (sb2 + sn2) / (g_ * g_);
  p0(kTheta, kBa + 1) = p0(kBa + 1, kTheta) = -sb2 / g_;
  p0(kTheta + 1, kBa) = p0(kBa, kTheta + 1) = sb2 / g_;
  const double sh = heading_std_;
  p0(kTheta + 2, kTheta + 2) = sh * sh;
  for (int i = 0; i < 3; ++i) {
    p0(kBg + i, kBg + i) = imu.gyro_turn_on_bias * imu.gyro_turn_on_bias;
    p0(kBa + i, kBa + i) = sb2;
  }
  p0(kBb, kBb) = 1e-6;  // the barometer is zeroed on the pad
  // A zero variance (a noise-free sensor) would make P singular: keep a floor.
  for (int i = 0; i < estimation::kErrorStates; ++i) p0(i, i) = std::max(p0(i, i), 1e-12);
  kf_->initialize(x0, p0);
}

void Navigation::measure(long long step, const sim::RigidState& truth, control::Measurement& out) {
  if (!kf_) {
    const sim::RigidState m = ideal_.measure(truth);
    for (int i = 0; i < sim::kRigidBodyStates; ++i) out.v[i] = m[i];
    return;
  }
  const sim::SensorReadings& r = suite_->read(step, truth);
  if (step == 0)
    initialize(r);
  else
    kf_->predict(r.gyro, r.accel, dt_);
  if (output_) output_->before_corrections(kf_->state());
  if (r.position_new) kf_->update_position(r.position, position_std_, suite_->position_latency_steps());
  if (r.velocity_new) kf_->update_velocity(r.velocity, velocity_std_, suite_->position_latency_steps());
  if (r.baro_new) kf_->update_baro(r.baro, baro_std_);
  if (r.mag_new) kf_->update_heading(r.heading, heading_std_);

  const estimation::NavState& x = kf_->state();
  if (output_) output_->after_corrections(x);
  const sim::Vec3 p = output_ ? output_->position(x) : x.p, v = output_ ? output_->velocity(x) : x.v;
  const sim::Vec3 e = ErrorStateKf::euler(output_ ? output_->attitude(x) : x.q);
  const sim::Vec3 rates = ErrorStateKf::euler_rates(e, r.gyro - x.bg);
  sim::RigidState& m = last_out_;
  m[sim::kX] = p.x();
  m[sim::kY] = p.y();
  m[sim::kZ] = p.z();
  m[sim::kDx] = v.x();
  m[sim::kDy] = v.y();
  m[sim::kDz] = v.z();
  m[sim::kPhi] = e[0];
  m[sim::kTheta] = e[1];
  m[sim::kPsi] = e[2];
  m[sim::kDphi] = rates[0];
  m[sim::kDtheta] = rates[1];
  m[sim::kDpsi] = rates[2];
  for (int i = 0; i < sim::kRigidBodyStates; ++i) out.v[i] = m[i];
  accumulate(step, truth);
}

void Navigation::accumulate(long long step, const sim::RigidState& truth) {
  const estimation::NavState& x = kf_->state();
  const sim::Vec3 p(truth[sim::kX], truth[sim::kY], truth[sim::kZ]);
  const sim::Vec3 v(truth[sim::kDx], truth[sim::kDy], truth[sim::kDz]);
  const Eigen::Quaterniond q =
      sim::SensorSuite::attitude(truth[sim::kPhi], truth[sim::kTheta], truth[sim::kPsi]);
  const sim::Vec3 dp = p - x.p, dv = v - x.v;
  const sim::Vec3 dth = ErrorStateKf::log(x.q.conjugate() * q);
  for (int i = 0; i < 3; ++i) sum_sq_p_[i] += dp[i] * dp[i];
  sum_sq_v_ += dv.squaredNorm();
  sum_sq_att_ += dth.squaredNorm();
  max_p_ = std::max(max_p_, dp.norm());
  max_att_ = std::max(max_att_, dth.norm());
  ++n_;
  if (step == 0 || step % nees_every_ != 0) return;
  Eigen::Matrix<double, estimation::kCoreStates, 1> err;
  err << dp, dv, dth, suite_->gyro_bias() - x.bg, suite_->accel_bias() - x.ba;
  const Eigen::Matrix<double, estimation::kCoreStates, estimation::kCoreStates> pc =
      kf_->covariance().topLeftCorner<estimation::kCoreStates, estimation::kCoreStates>();
  last_nees_ = err.dot(pc.ldlt().solve(err));
  nees_sum_ += last_nees_;
  ++nees_n_;
  static const std::array<double, 2> kBounds = chi_square_95(estimation::kCoreStates);
  if (last_nees_ >= kBounds[0] && last_nees_ <= kBounds[1]) ++nees_inside_;
}

std::optional<sim::EstimationMetrics> Navigation::metrics() const {
  if (!kf_) return std::nullopt;
  sim::EstimationMetrics m;
  const double n = static_cast<double>(std::max<long long>(n_, 1));
  for (int i = 0; i < 3; ++i) m.position_rmse[i] = std::sqrt(sum_sq_p_[i] / n);
  m.position_rmse_3d = std::sqrt((sum_sq_p_[0] + sum_sq_p_[1] + sum_sq_p_[2]) / n);
  m.position_max_error = max_p_;
  m.velocity_rmse_3d = std::sqrt(sum_sq_v_ / n);
  m.attitude_rmse = std::sqrt(sum_sq_att_ / n);
  m.attitude_max_error = max_att_;
  m.nees_samples = nees_n_;
  if (nees_n_ > 0) {
    const double k = static_cast<double>(nees_n_);
    m.nees_mean = nees_sum_ / k;
    const std::array<double, 2> b = chi_square_95(estimation::kCoreStates * k);
    m.nees_mean_bounds = {b[0] / k, b[1] / k};
    m.nees_in_bounds = static_cast<double>(nees_inside_) / k;
  }
  return m;
}

int Navigation::write_columns(double* v) const {
  const sim::SensorReadings& r = suite_->last();
  const estimation::NavState& x = kf_->state();
  const estimation::Covariance& p = kf_->covariance();
  int k = 0;
  for (int i = 0; i < 3; ++i) v[k++] = r.gyro[i];
  for (int i = 0; i < 3; ++i) v[k++] = r.accel[i];
  for (int i = 0; i < 3; ++i) v[k++] = r.position[i];
  v[k++] = r.baro;
  v[k++] = r.heading;
  // The estimate as the controller got it (x, y, z, dx, dy, dz, φ, θ, ψ, φ̇, θ̇, ψ̇), then the biases.
  for (int i : {sim::kX, sim::kY, sim::kZ, sim::kDx, sim::kDy, sim::kDz, sim::kPhi, sim::kTheta, sim::kPsi,
                sim::kDphi, sim::kDtheta, sim::kDpsi})
    v[k++] = last_out_[i];
  for (int i = 0; i < 3; ++i) v[k++] = x.bg[i];
  for (int i = 0; i < 3; ++i) v[k++] = x.ba[i];
  v[k++] = x.bb;
  for (int i = 0; i < estimation::kErrorStates; ++i) v[k++] = p(i, i);
  v[k++] = last_nees_;
  if (suite_->has_gnss())
    for (int i = 0; i < 3; ++i) v[k++] = r.velocity[i];
  return k;
}

}  // namespace octosim::engine
