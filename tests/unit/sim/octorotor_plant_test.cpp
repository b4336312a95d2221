#include "sim/octorotor_plant.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "sim/disturbances.hpp"

namespace octosim::sim {
namespace {

struct NoDisturbance final : DisturbanceSource {
  DisturbanceSample at(double) const override { return {}; }
};

class OctorotorPlantTest : public ::testing::Test {
 protected:
  PlantParams p;
  OctorotorPlant plant{p};
  Thrusts healthy = Thrusts::Ones();
  PlantState rest = PlantState::Zero();

  PlantState accel(const PlantState& s, const Thrusts& f, const PlantParams& q,
                   const DisturbanceSample& d = {}) const {
    return plant.derivative(s, f, healthy, q, d);
  }
};

TEST_F(OctorotorPlantTest, HoverThrustGivesZeroAcceleration) {
  rest[kZ] = 2.0;
  const Thrusts f = Thrusts::Constant(p.mass * p.g / 8.0);
  const PlantState d = accel(rest, f, p);
  for (int i = 0; i < kRigidBodyStates; ++i) EXPECT_NEAR(d[i], 0.0, 1e-14) << kStateNames[i];
}

TEST_F(OctorotorPlantTest, FreeFallFromRestIsMinusG) {
  const PlantState d = accel(rest, Thrusts::Zero(), p);
  EXPECT_DOUBLE_EQ(d[kDz], -p.g);
  EXPECT_DOUBLE_EQ(d[kDx], 0.0);
  // With vertical speed, the drag −K3/m ż opposes it.
  PlantState s = rest;
  s[kDz] = -3.0;
  EXPECT_NEAR(accel(s, Thrusts::Zero(), p)[kDz], -p.g + p.K3 / p.mass * 3.0, 1e-15);
}

TEST_F(OctorotorPlantTest, MoreThrustOnTheLeftArmsRollsPositive) {
  Thrusts f = Thrusts::Constant(2.0);
  for (int j = 4; j < 8; ++j) f[j] += 0.1;  // arms 3, 4 are on the left (+Y)
  const PlantState d = accel(rest, f, p);
  EXPECT_GT(d[kDphi], 0.0);
  EXPECT_NEAR(d[kDtheta], 0.0, 1e-12);
  EXPECT_NEAR(d[kDpsi], 0.0, 1e-12);
}

TEST_F(OctorotorPlantTest, MoreThrustOnTheRearArmsPitchesPositive) {
  Thrusts f = Thrusts::Constant(2.0);
  for (int j = 2; j < 6; ++j) f[j] += 0.1;  // arms 2, 3 are at the rear (−X)
  const PlantState d = accel(rest, f, p);
  EXPECT_GT(d[kDtheta], 0.0);
  EXPECT_NEAR(d[kDphi], 0.0, 1e-12);
  // Positive pitch tilts thrust towards +x: once pitched, the vehicle accelerates forward.
  PlantState tilted = rest;
  tilted[kTheta] = 0.1;
  EXPECT_GT(accel(tilted, Thrusts::Constant(2.0), p)[kDx], 0.0);
}

TEST_F(OctorotorPlantTest, MoreThrustOnClockwiseRotorsYawsPositive) {
  Thrusts f = Thrusts::Constant(2.0);
  for (int j : {1, 2, 5, 6}) f[j] += 0.1;  // rotors 2, 3, 6, 7
  const PlantState d = accel(rest, f, p);
  EXPECT_GT(d[kDpsi], 0.0);
  EXPECT_NEAR(d[kDphi], 0.0, 1e-12);
  EXPECT_NEAR(d[kDtheta], 0.0, 1e-12);
}

// The gyroscopic term, derived here from Euler's equation: τ_gyro = −ω × H with
// H = J_H Σ spin_j Ω_j ẑ (spin +1 for CCW seen from above).
Eigen::Vector3d gyroscopic_from_euler(const PlantParams& p, const Thrusts& f, const Eigen::Vector3d& omega) {
  const auto geo = coaxial_x_geometry(p.arm);
  double hz = 0.0;
  for (int j = 0; j < kRotors; ++j) hz += p.rotor_inertia * geo[j].spin * std::sqrt(f[j] / p.lift);
  const Eigen::Vector3d tau = -omega.cross(Eigen::Vector3d(0, 0, hz));
  return {tau.x() / p.Ix, tau.y() / p.Iy, tau.z() / p.Iz};
}

TEST_F(OctorotorPlantTest, GyroscopicSignsPhysicalMatchEulerAndPaperIsOpposite) {
  Thrusts f = Thrusts::Constant(1.9);
  for (int j : {1, 2, 5, 6}) f[j] = 2.5;  // CW rotors faster: Ω̄ > 0
  PlantState s = rest;
  s[kDphi] = 0.7;
  s[kDtheta] = -0.4;
  const Eigen::Vector3d omega(0.7, -0.4, 0.0);
  PlantParams no_gyro = p;
  no_gyro.rotor_inertia = 0.0;
  const PlantState base = accel(s, f, no_gyro);

  PlantParams phys = p;
  phys.gyroscopic = Gyroscopic::physical;
  const Eigen::Vector3d expected = gyroscopic_from_euler(p, f, omega);
  const PlantState d_phys = accel(s, f, phys);
  EXPECT_NEAR(d_phys[kDphi] - base[kDphi], expected.x(), 1e-12);
  EXPECT_NEAR(d_phys[kDtheta] - base[kDtheta], expected.y(), 1e-12);
  EXPECT_GT(std::abs(expected.x()), 1e-4);

  const PlantState d_paper = accel(s, f, p);
  EXPECT_NEAR(d_paper[kDphi] - base[kDphi], -expected.x(), 1e-12);
  EXPECT_NEAR(d_paper[kDtheta] - base[kDtheta], -expected.y(), 1e-12);
}

TEST_F(OctorotorPlantTest, RotationalDragPaperAlwaysPushesOneWaySignedOpposesMotion) {
  const Thrusts f = Thrusts::Constant(p.mass * p.g / 8.0);
  PlantParams no_gyro = p;
  no_gyro.rotor_inertia = 0.0;
  for (double rate : {-2.0, 2.0}) {
    PlantState s = rest;
    s[kDphi] = rate;
    const double paper = accel(s, f, no_gyro)[kDphi];
    EXPECT_NEAR(paper, -p.K4 / p.Ix * 4.0, 1e-13);
    PlantParams signed_drag = no_gyro;
    signed_drag.rotational_drag = RotationalDrag::signed_;
    EXPECT_NEAR(accel(s, f, signed_drag)[kDphi], -p.K4 / p.Ix * rate * std::abs(rate), 1e-13);
  }
}

TEST_F(OctorotorPlantTest, WindAsForceIsDividedByTheMassInForce) {
  DisturbanceSample d;
  d.wind = Vec3(0.8, 0.0, 0.0);
  d.wind_is_force = true;
  const Thrusts f = Thrusts::Constant(p.mass * p.g / 8.0);
  EXPECT_NEAR(accel(rest, f, p, d)[kDx], 0.8 / p.mass, 1e-15);
  d.wind_is_force = false;
  EXPECT_NEAR(accel(rest, f, p, d)[kDx], 0.8, 1e-15);
  d.torque = Vec3(0.0, 0.0, 0.05);
  EXPECT_NEAR(accel(rest, f, p, d)[kDpsi], 0.05, 1e-15);
}

TEST_F(OctorotorPlantTest, MotorLagIsFirstOrder) {
  PlantParams lag = p;
  lag.motor_tau = 0.05;
  PlantState s = rest;
  const Thrusts cmd = Thrusts::Constant(2.0);
  NoDisturbance none;
  const double h = 1e-4;
  for (int i = 0; i < 500; ++i) s = plant.step(i * h, h, s, cmd, healthy, lag, none);  // one τ
  EXPECT_NEAR(s[kRigidBodyStates], 2.0 * (1.0 - std::exp(-1.0)), 1e-9);
}

// Halving dt cuts the global error of RK4 about 16× on a smooth trajectory.
TEST_F(OctorotorPlantTest, Rk4ConvergesWithOrderFour) {
  PlantState s0 = rest;
  s0[kZ] = 5.0;
  s0[kDx] = 0.5;
  s0[kDphi] = 0.3;
  s0[kDtheta] = -0.2;
  s0[kDpsi] = 0.5;
  Thrusts f = Thrusts::Constant(2.0);
  f[0] = 2.2, f[5] = 1.8, f[6] = 2.1;
  NoDisturbance none;
  const auto run = [&](int n) {
    PlantState s = s0;
    const double h = 1.0 / n;
    for (int i = 0; i < n; ++i) s = plant.step(i * h, h, s, f, healthy, p, none);
    return s;
  };
  const PlantState ref = run(4096);
  const double e1 = (run(16) - ref).head<kRigidBodyStates>().norm();
  const double e2 = (run(32) - ref).head<kRigidBodyStates>().norm();
  const double e3 = (run(64) - ref).head<kRigidBodyStates>().norm();
  EXPECT_NEAR(e1 / e2, 16.0, 2.0);
  EXPECT_NEAR(e2 / e3, 16.0, 2.0);
}

TEST_F(OctorotorPlantTest, LostRotorAppliesNoThrust) {
  Thrusts lambda = healthy;
  lambda[2] = 0.0;
  const Thrusts applied = plant.applied_thrust(rest, Thrusts::Constant(2.0), lambda, p);
  EXPECT_EQ(applied[2], 0.0);
  EXPECT_EQ(applied[3], 2.0);
}

}  // namespace
}  // namespace octosim::sim
