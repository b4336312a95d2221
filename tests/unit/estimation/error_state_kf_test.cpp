#include "estimation/error_state_kf.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace octosim::estimation {
namespace {

constexpr double kG = 9.81;

Quat attitude(double phi, double theta, double psi) {
  return Quat(Eigen::AngleAxisd(psi, Vec3::UnitZ()) * Eigen::AngleAxisd(theta, Vec3::UnitY()) *
              Eigen::AngleAxisd(phi, Vec3::UnitX()));
}

/// A closed-form flight: position, velocity and ZYX attitude at t, all smooth and exciting
/// every axis (so every bias is observable).
struct Truth {
  Vec3 p, v;
  Quat q;
};
Truth truth_at(double t) {
  Truth x;
  x.p = Vec3(std::sin(0.5 * t), std::cos(0.3 * t), 1.0 + 0.2 * std::sin(0.4 * t));
  x.v = Vec3(0.5 * std::cos(0.5 * t), -0.3 * std::sin(0.3 * t), 0.08 * std::cos(0.4 * t));
  x.q = attitude(0.15 * std::sin(0.9 * t), 0.12 * std::cos(0.7 * t), 0.4 * std::sin(0.2 * t));
  return x;
}

/// What a noise-free delta-angle / delta-velocity IMU reports over [t − dt, t]
/// (sim/sensors/sensor_suite.hpp).
void imu_sample(double t, double dt, const Vec3& bg, const Vec3& ba, Vec3& gyro, Vec3& accel) {
  const Truth a = truth_at(t - dt), b = truth_at(t);
  const Vec3 rotvec = ErrorStateKf::log(a.q.conjugate() * b.q);
  const Quat mid = a.q * ErrorStateKf::exp(0.5 * rotvec);
  gyro = rotvec / dt + bg;
  accel = mid.conjugate() * ((b.v - a.v) / dt + Vec3(0.0, 0.0, kG)) + ba;
}

EskfNoise small_noise() {
  EskfNoise n;
  n.gyro_noise_density = 1e-4;
  n.accel_noise_density = 1e-3;
  n.gyro_bias_walk = 1e-6;
  n.accel_bias_walk = 1e-5;
  n.baro_drift = 1e-4;
  n.g = kG;
  n.max_delay_steps = 20;
  return n;
}

TEST(ErrorStateKfTest, EulerRoundTripsAndRatesMatchFiniteDifferences) {
  const Vec3 e(0.3, -0.2, 2.5);
  EXPECT_LT((ErrorStateKf::euler(attitude(e[0], e[1], e[2])) - e).norm(), 1e-12);
  // Body rate of a moving Euler triple, by finite differences, mapped back to the Euler rates.
  const Vec3 rates(0.4, -0.7, 1.1);
  const double h = 1e-6;
  const Quat q0 = attitude(e[0], e[1], e[2]);
  const Quat q1 = attitude(e[0] + rates[0] * h, e[1] + rates[1] * h, e[2] + rates[2] * h);
  const Vec3 omega = ErrorStateKf::log(q0.conjugate() * q1) / h;
  EXPECT_LT((ErrorStateKf::euler_rates(e, omega) - rates).norm(), 1e-5);
}

TEST(ErrorStateKfTest, NoiseFreeImuPropagationIsExact) {
  // Started on the truth with no bias, the noise-free IMU alone keeps the filter on it.
  const double dt = 1e-3;
  ErrorStateKf kf(small_noise());
  NavState x0;
  const Truth t0 = truth_at(0.0);
  x0.p = t0.p;
  x0.v = t0.v;
  x0.q = t0.q;
  kf.initialize(x0, Covariance::Identity() * 1e-6);
  Vec3 gyro, accel;
  for (int k = 1; k <= 5000; ++k) {
    imu_sample(k * dt, dt, Vec3::Zero(), Vec3::Zero(), gyro, accel);
    kf.predict(gyro, accel, dt);
  }
  const Truth t = truth_at(5.0);
  EXPECT_LT(ErrorStateKf::log(kf.state().q.conjugate() * t.q).norm(), 1e-9);
  EXPECT_LT((kf.state().v - t.v).norm(), 1e-5);
  EXPECT_LT((kf.state().p - t.p).norm(), 1e-5);
}

TEST(ErrorStateKfTest, ConvergesToTheTrueStateOnNoiseFreeImuAndPosition) {
  const double dt = 1e-3;
  const Vec3 bg(0.01, -0.02, 0.005), ba(0.1, -0.05, 0.2);
  ErrorStateKf kf(small_noise());
  NavState x0;  // wrong by 0.5 m, 0.3 m/s, 0.1 rad and every bias
  const Truth t0 = truth_at(0.0);
  x0.p = t0.p + Vec3(0.5, -0.3, 0.2);
  x0.v = t0.v + Vec3(0.3, 0.0, -0.2);
  x0.q = t0.q * ErrorStateKf::exp(Vec3(0.1, -0.05, 0.1));
  Covariance p0 = Covariance::Zero();
  for (int i = 0; i < 3; ++i) {
    p0(kP + i, kP + i) = 0.25;
    p0(kV + i, kV + i) = 0.1;
    p0(kTheta + i, kTheta + i) = 0.02;
    p0(kBg + i, kBg + i) = 1e-3;
    p0(kBa + i, kBa + i) = 0.05;
  }
  p0(kBb, kBb) = 1e-4;
  kf.initialize(x0, p0);
  Vec3 gyro, accel;
  const int steps = 60000;
  for (int k = 1; k <= steps; ++k) {
    const double t = k * dt;
    imu_sample(t, dt, bg, ba, gyro, accel);
    kf.predict(gyro, accel, dt);
    if (k % 10 == 0) kf.update_position(truth_at(t).p, Vec3::Constant(1e-3), 0);
    if (k % 20 == 0) kf.update_heading(ErrorStateKf::euler(truth_at(t).q)[2], 1e-3);
  }
  const Truth t = truth_at(steps * dt);
  EXPECT_LT((kf.state().p - t.p).norm(), 1e-4);
  EXPECT_LT((kf.state().v - t.v).norm(), 1e-3);
  // Attitude is seen only through the position (σ 1 mm) and the heading: to the filter's own σ.
  const Vec3 dth = ErrorStateKf::log(kf.state().q.conjugate() * t.q);
  EXPECT_LT(dth.norm(), 1e-3);
  for (int i = 0; i < 3; ++i)
    EXPECT_LT(std::abs(dth[i]), 4.0 * std::sqrt(kf.covariance()(kTheta + i, kTheta + i)));
  EXPECT_LT((kf.state().bg - bg).norm(), 1e-4);
  EXPECT_LT((kf.state().ba - ba).norm(), 5e-3);
  // And it knows it: the covariance has shrunk to the same order.
  const double position_variance = kf.covariance().block<3, 3>(kP, kP).trace();
  EXPECT_LT(position_variance, 1e-6);
}

TEST(ErrorStateKfTest, DelayedPositionIsComparedWithThePastState) {
  // A fix 20 steps old of a moving vehicle matches the state of 20 steps ago, not today's.
  const double dt = 1e-3;
  ErrorStateKf kf(small_noise());
  NavState x0;
  const Truth t0 = truth_at(0.0);
  x0.p = t0.p;
  x0.v = t0.v;
  x0.q = t0.q;
  kf.initialize(x0, Covariance::Identity() * 1e-4);
  Vec3 gyro, accel;
  for (int k = 1; k <= 1000; ++k) {
    imu_sample(k * dt, dt, Vec3::Zero(), Vec3::Zero(), gyro, accel);
    kf.predict(gyro, accel, dt);
  }
  const Vec3 before = kf.state().p;
  kf.update_position(truth_at(0.98).p, Vec3::Constant(1e-3), 20);
  EXPECT_LT((kf.state().p - before).norm(), 1e-6);                // nothing to correct
  kf.update_position(truth_at(0.98).p, Vec3::Constant(1e-3), 0);  // taken as today's: a wrong jump
  EXPECT_GT((kf.state().p - before).norm(), 1e-4);
}

TEST(ErrorStateKfTest, RejectsANegativeDelayBound) {
  EskfNoise n = small_noise();
  n.max_delay_steps = -1;
  EXPECT_THROW(ErrorStateKf{n}, std::invalid_argument);
}

}  // namespace
}  // namespace octosim::estimation
