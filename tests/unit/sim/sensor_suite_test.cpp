#include "sim/sensors/sensor_suite.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace octosim::sim {
namespace {

constexpr double kDt = 1e-3;
constexpr double kG = 9.81;

/// Mean and standard deviation of a sample.
struct Stats {
  double mean = 0.0, std = 0.0;
};
Stats stats(const std::vector<double>& x) {
  Stats s;
  for (double v : x) s.mean += v;
  s.mean /= static_cast<double>(x.size());
  for (double v : x) s.std += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(s.std / static_cast<double>(x.size() - 1));
  return s;
}

/// A suite whose only error is the one the test looks at.
SensorConfig quiet(SensorSuiteModel model) {
  SensorConfig c;
  c.model = model;
  c.imu = ImuConfig{0.0, 0.0, 0.0, 34.91, 0.0, 0.0, 0.0, 235.4};
  c.mocap.position_std = 0.0;
  c.mocap.latency = 0.0;
  c.gnss.horizontal_std = c.gnss.vertical_std = c.gnss.velocity_std = 0.0;
  c.baro.noise_std = c.baro.drift = 0.0;
  c.mag.heading_std = 0.0;
  return c;
}

RigidState at_rest(double z = 0.0) {
  RigidState s = RigidState::Zero();
  s[kZ] = z;
  return s;
}

TEST(SensorSuiteTest, WhiteNoiseHasTheDensitysStandardDeviation) {
  SensorConfig c = quiet(SensorSuiteModel::imu_mocap);
  c.imu.gyro_noise_density = 2.443e-4;
  c.imu.accel_noise_density = 1.716e-3;
  SensorSuite s(c, kDt, kG, 7);
  std::vector<double> gx, az;
  for (long long k = 0; k < 100000; ++k) {
    const SensorReadings& r = s.read(k, at_rest());
    gx.push_back(r.gyro.x());
    az.push_back(r.accel.z());
  }
  const Stats g = stats(gx), a = stats(az);
  EXPECT_NEAR(g.std, 2.443e-4 / std::sqrt(kDt), 0.01 * 2.443e-4 / std::sqrt(kDt));
  EXPECT_NEAR(g.mean, 0.0, 4.0 * g.std / std::sqrt(1e5));
  EXPECT_NEAR(a.std, 1.716e-3 / std::sqrt(kDt), 0.01 * 1.716e-3 / std::sqrt(kDt));
  EXPECT_NEAR(a.mean, kG, 4.0 * a.std / std::sqrt(1e5));  // specific force at rest: +g up
}

TEST(SensorSuiteTest, BiasRandomWalkGrowsAsWalkTimesRootTime) {
  // With no white noise the gyro reads its bias: the increments over L steps have σ = w √(L dt).
  SensorConfig c = quiet(SensorSuiteModel::imu_mocap);
  c.imu.gyro_bias_walk = 1e-3;
  c.imu.accel_bias_walk = 2e-3;
  const int lag = 100;
  std::vector<double> dg, da;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    SensorSuite s(c, kDt, kG, seed);
    Vec3 g0 = Vec3::Zero(), a0 = Vec3::Zero();
    for (long long k = 0; k <= 20000; ++k) {
      const SensorReadings& r = s.read(k, at_rest());
      if (k % lag == 0) {
        if (k > 0) {
          dg.push_back(r.gyro.y() - g0.y());
          da.push_back(r.accel.x() - a0.x());
        }
        g0 = r.gyro;
        a0 = r.accel;
      }
    }
  }
  const double n = static_cast<double>(dg.size());  // 4000 increments: σ of σ̂ ≈ 1.1 %
  EXPECT_NEAR(stats(dg).std, 1e-3 * std::sqrt(lag * kDt), 0.05 * 1e-3 * std::sqrt(lag * kDt)) << n;
  EXPECT_NEAR(stats(da).std, 2e-3 * std::sqrt(lag * kDt), 0.05 * 2e-3 * std::sqrt(lag * kDt));
}

TEST(SensorSuiteTest, TurnOnBiasesSpreadAsConfiguredAcrossSeeds) {
  SensorConfig c = quiet(SensorSuiteModel::imu_mocap);
  c.imu.gyro_turn_on_bias = 1.745e-3;
  c.imu.accel_turn_on_bias = 0.0196;
  std::vector<double> g, a;
  for (std::uint64_t seed = 0; seed < 1000; ++seed) {
    SensorSuite s(c, kDt, kG, seed);
    const SensorReadings& r = s.read(0, at_rest());
    g.push_back(r.gyro.z());
    a.push_back(r.accel.y());
    EXPECT_EQ(s.gyro_bias(), r.gyro);  // what the metrics take as the truth
  }
  EXPECT_NEAR(stats(g).std, 1.745e-3, 0.07 * 1.745e-3);  // 1000 draws: σ of σ̂ ≈ 2.2 %
  EXPECT_NEAR(stats(a).std, 0.0196, 0.07 * 0.0196);
}

TEST(SensorSuiteTest, GyroAndAccelerometerSaturate) {
  SensorConfig c = quiet(SensorSuiteModel::imu_mocap);
  c.imu.gyro_range = 1.0;
  c.imu.accel_range = 5.0;
  SensorSuite s(c, kDt, kG, 1);
  s.read(0, at_rest());
  RigidState spun = at_rest();
  spun[kPsi] = 0.01;  // 10 rad/s over one step
  spun[kDz] = 0.1;    // and 100 m/s² up
  const SensorReadings& r = s.read(1, spun);
  EXPECT_DOUBLE_EQ(r.gyro.z(), 1.0);
  EXPECT_DOUBLE_EQ(r.accel.z(), 5.0);
}

TEST(SensorSuiteTest, NoiseFreeImuIntegratesBackToTheAttitudeAndVelocity) {
  SensorSuite s(quiet(SensorSuiteModel::imu_mocap), kDt, kG, 1);
  auto state = [](double t) {
    RigidState x = RigidState::Zero();
    x[kPhi] = 0.2 * std::sin(2.0 * t);
    x[kTheta] = 0.1 * std::cos(3.0 * t);
    x[kPsi] = 0.5 * t;
    x[kDx] = std::sin(t);
    x[kDz] = 0.3 * t;
    return x;
  };
  Eigen::Quaterniond q = SensorSuite::attitude(0.0, 0.1, 0.0);
  Vec3 v(0.0, 0.0, 0.0);
  s.read(0, state(0.0));
  for (long long k = 1; k <= 2000; ++k) {
    const SensorReadings& r = s.read(k, state(k * kDt));
    const Vec3 w = r.gyro * kDt;
    const Eigen::Quaterniond mid = q * Eigen::Quaterniond(Eigen::AngleAxisd(0.5 * w.norm(), w.normalized()));
    v += (mid * r.accel - Vec3(0.0, 0.0, kG)) * kDt;
    q = q * Eigen::Quaterniond(Eigen::AngleAxisd(w.norm(), w.normalized()));
  }
  const RigidState end = state(2.0);
  EXPECT_LT(q.angularDistance(SensorSuite::attitude(end[kPhi], end[kTheta], end[kPsi])), 1e-9);
  EXPECT_LT((v - Vec3(end[kDx], end[kDy], end[kDz])).norm(), 1e-9);
}

TEST(SensorSuiteTest, GnssArrivesAtItsRateAfterItsLatencyWithItsGradesNoise) {
  SensorConfig c;
  c.model = SensorSuiteModel::imu_gnss;
  c.gnss.rate = 10.0;
  c.gnss.latency = 0.05;
  for (GnssGrade grade : {GnssGrade::rtk, GnssGrade::standard}) {
    c.gnss_grade = grade;
    const GnssFigures f = gnss_figures(grade);
    SensorSuite s(c, kDt, kG, 3);
    std::vector<double> ex, ez, ev;
    for (long long k = 0; k < 200000; ++k) {
      RigidState x = at_rest(2.0);
      x[kX] = 1e-3 * static_cast<double>(k);  // moving at 1 m/s: a stale fix shows its age
      x[kDx] = 1.0;
      const SensorReadings& r = s.read(k, x);
      const bool due = k >= 50 && (k - 50) % 100 == 0;
      ASSERT_EQ(r.position_new, due) << k;
      ASSERT_EQ(r.velocity_new, due) << k;
      if (!due) continue;
      ex.push_back(r.position.x() - 1e-3 * static_cast<double>(k - 50));  // sampled 50 steps ago
      ez.push_back(r.position.z() - 2.0);
      ev.push_back(r.velocity.x() - 1.0);
    }
    // 2000 fixes: σ of σ̂ ≈ 1.6 %.
    EXPECT_NEAR(stats(ex).std, f.horizontal_std, 0.06 * f.horizontal_std);
    EXPECT_NEAR(stats(ez).std, f.vertical_std, 0.06 * f.vertical_std);
    EXPECT_NEAR(stats(ev).std, f.velocity_std, 0.06 * f.velocity_std);
    EXPECT_NEAR(stats(ex).mean, 0.0, 4.0 * f.horizontal_std / std::sqrt(2000.0));
  }
}

TEST(SensorSuiteTest, BarometerDriftsAndMagnetometerHasItsHeadingNoise) {
  SensorConfig c = quiet(SensorSuiteModel::imu_mocap);
  c.baro.drift = 0.01;
  c.mag.heading_std = 0.015;
  c.baro.rate = c.mag.rate = 50.0;
  std::vector<double> drift, heading;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    SensorSuite s(c, kDt, kG, seed);
    double first = 0.0;
    for (long long k = 0; k <= 10000; ++k) {
      RigidState x = at_rest(1.0);
      x[kPsi] = 3.1;
      const SensorReadings& r = s.read(k, x);
      EXPECT_EQ(r.baro_new, k % 20 == 0);
      if (k == 0) first = r.baro;
      if (r.mag_new && k % 1000 == 0) heading.push_back(std::remainder(r.heading - 3.1, 2.0 * M_PI));
      if (k == 10000) drift.push_back(r.baro - first);
    }
  }
  EXPECT_NEAR(stats(drift).std, 0.01 * std::sqrt(10.0), 0.15 * 0.01 * std::sqrt(10.0));  // 200 runs
  EXPECT_NEAR(stats(heading).std, 0.015, 0.1 * 0.015);                                   // 2200 draws
}

TEST(SensorSuiteTest, RefusesRatesThatAreNotWholeControlPeriodsAndTheIdealModel) {
  SensorConfig c;
  c.model = SensorSuiteModel::imu_mocap;
  c.mocap.rate = 300.0;  // 3.33 ms
  EXPECT_THROW(SensorSuite(c, kDt, kG, 1), std::invalid_argument);
  c.mocap.rate = 100.0;
  c.mocap.latency = 0.0015;
  EXPECT_THROW(SensorSuite(c, kDt, kG, 1), std::invalid_argument);
  c.model = SensorSuiteModel::ideal;
  EXPECT_THROW(SensorSuite(SensorConfig{}, kDt, kG, 1), std::invalid_argument);
}

TEST(SensorSuiteTest, TheSameSeedGivesTheSameReadings) {
  SensorConfig c;
  c.model = SensorSuiteModel::imu_gnss;
  SensorSuite a(c, kDt, kG, 42), b(c, kDt, kG, 42), other(c, kDt, kG, 43);
  for (long long k = 0; k < 1000; ++k) {
    const RigidState x = at_rest(1.0);
    const Vec3 ga = a.read(k, x).gyro, gb = b.read(k, x).gyro, go = other.read(k, x).gyro;
    ASSERT_EQ(ga, gb);
    ASSERT_NE(ga, go);
  }
}

}  // namespace
}  // namespace octosim::sim
