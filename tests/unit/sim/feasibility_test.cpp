#include "sim/feasibility.hpp"

#include <gtest/gtest.h>

#include <random>

#include "sim/coaxial_pair.hpp"

namespace octosim::sim {
namespace {

constexpr double kArm = 0.23;
constexpr double kKappa = 3.2320e-7 / 2.9842e-5;
constexpr double kMax = 6.0;
constexpr double kG = 9.81;

const Effectiveness& airframe() {
  static const Effectiveness a = coaxial_x_effectiveness(kArm, kKappa);
  return a;
}

Vec4 hover(double mass) {
  return {mass * kG, 0.0, 0.0, 0.0};
}

TEST(FeasibilityTest, FortyKilogramsOnEightSixNewtonRotorsIsInfeasibleByHand) {
  // Eight rotors all at 6 N give 48 N with zero torques (four CW, four CCW, symmetric arms):
  // the most thrust there is. 40 kg needs 392.4 N: α* = 48 / 392.4, margin 48 − 392.4 N.
  const Feasibility f = check_wrench(airframe(), Thrusts::Ones(), kMax, hover(40.0));
  EXPECT_FALSE(f.feasible());
  EXPECT_NEAR(f.capacity, 48.0 / (40.0 * kG), 1e-12);
  EXPECT_NEAR(f.margin(), 48.0 - 40.0 * kG, 1e-9);
  EXPECT_DOUBLE_EQ(f.needed, 40.0 * kG);
}

TEST(FeasibilityTest, NominalHoverHasThreeTimesItsThrust) {
  const Feasibility f = check_wrench(airframe(), Thrusts::Ones(), kMax, hover(1.6));
  EXPECT_TRUE(f.feasible());
  EXPECT_NEAR(f.capacity, 48.0 / (1.6 * kG), 1e-12);
}

TEST(FeasibilityTest, ALostRotorLeavesThirtySixNewtonsOfBalancedThrust) {
  // Rotor 3 lost: roll and pitch balance need arm sums S1 = S3 and S2 = S4 (coaxial X), and arm 2
  // has only rotor 4: S2 = S4 <= 6 N, S1 = S3 <= 12 N, 36 N in all; F4 = F7 = 6 N, F8 = 0
  // balance the yaw. So 3.6 kg (35.3 N) is feasible by 0.68 N and 3.7 kg is not.
  Thrusts lambda = Thrusts::Ones();
  lambda[2] = 0.0;
  const Feasibility light = check_wrench(airframe(), lambda, kMax, hover(3.6));
  EXPECT_TRUE(light.feasible());
  EXPECT_NEAR(light.margin(), 36.0 - 3.6 * kG, 1e-9);
  const Feasibility heavy = check_wrench(airframe(), lambda, kMax, hover(3.7));
  EXPECT_FALSE(heavy.feasible());
  EXPECT_NEAR(heavy.capacity, 36.0 / (3.7 * kG), 1e-12);
  // Both rotors of arm 2 lost: S2 = S4 = 0, 24 N.
  lambda[3] = 0.0;
  EXPECT_NEAR(check_wrench(airframe(), lambda, kMax, hover(1.0)).capacity, 24.0 / kG, 1e-12);
  // A half-effective rotor 3: arm 2 gives at most 9 N, so S4 = 9 N too, 42 N.
  lambda = Thrusts::Ones();
  lambda[2] = 0.5;
  EXPECT_NEAR(check_wrench(airframe(), lambda, kMax, hover(1.0)).capacity, 42.0 / kG, 1e-12);
}

TEST(FeasibilityTest, NoRotorLeftGivesNothing) {
  const Feasibility f = check_wrench(airframe(), Thrusts::Zero(), kMax, hover(1.0));
  EXPECT_EQ(f.capacity, 0.0);
  EXPECT_NEAR(f.margin(), -kG, 1e-12);
}

TEST(FeasibilityTest, YawAndThrustShareTheRotors) {
  // u3 = C + D and u6 = κ (C − D), C the CW rotors' sum (2, 3, 6, 7: one per arm, so balanced)
  // and D the CCW rotors', each in [0, 24] N. (24 N, κ 24 N m): C = 24, D = 0, on the boundary.
  // (48 N, κ 24 N m) scaled by α needs C = 36 α <= 24: α* = 2/3. A yaw above the thrust needs
  // D < 0: nothing of it can be given.
  const double k = kKappa;
  EXPECT_NEAR(check_wrench(airframe(), Thrusts::Ones(), kMax, {24.0, 0, 0, k * 24}).capacity, 1.0, 1e-9);
  EXPECT_NEAR(check_wrench(airframe(), Thrusts::Ones(), kMax, {48.0, 0, 0, k * 24}).capacity, 2.0 / 3.0,
              1e-9);
  EXPECT_NEAR(check_wrench(airframe(), Thrusts::Ones(), kMax, {24.0, 0, 0, k * 48}).capacity, 0.0, 1e-9);
}

TEST(FeasibilityTest, RandomRotorThrustsAreFeasibleAndSupportPointsAreOnTheBoundary) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uf(0.0, kMax), ul(0.0, 1.0), ud(-1.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    Thrusts lambda;
    for (int j = 0; j < kRotors; ++j) lambda[j] = trial % 3 == 0 ? 1.0 : ul(rng);
    if (trial % 5 == 1) lambda[trial % kRotors] = 0.0;
    WrenchCapacity c(airframe(), kMax);
    c.set_lambda(lambda);
    const Effectiveness b = airframe() * lambda.asDiagonal();
    Thrusts f;
    for (int j = 0; j < kRotors; ++j) f[j] = uf(rng);
    EXPECT_GE(c.check(b * f).capacity, 1.0 - 1e-9) << trial;  // a thrust in the box gives it
    // The wrench that maximises d·u over the rotors' zonotope is on its boundary: α* = 1 exactly.
    const Vec4 d(ud(rng), ud(rng), ud(rng), ud(rng));
    Thrusts support;
    for (int j = 0; j < kRotors; ++j) support[j] = b.col(j).dot(d) > 0 ? kMax : 0.0;
    const Vec4 w = b * support;
    if (w.norm() > 1e-6) {
      EXPECT_NEAR(c.check(w).capacity, 1.0, 1e-9) << trial;
    }
  }
}

TEST(FeasibilityTest, NeededWrenchAddsTheReferenceAccelerationAndCancelsTheDisturbances) {
  PlantParams p;
  DisturbanceSample d;
  d.wind = Vec3(0.3, 0.0, -0.4);
  d.torque = Vec3(0.1, -0.2, 0.05);
  const Vec4 w = needed_wrench(p, Vec3::Zero(), Vec3(0.0, 0.0, 1.0), 0.5, d);
  const Vec3 force = p.mass * Vec3(-0.3, 0.0, 1.0 + p.g + 0.4);
  EXPECT_NEAR(w[0], force.norm(), 1e-12);
  EXPECT_NEAR(w[1], -p.Ix * 0.1, 1e-15);
  EXPECT_NEAR(w[2], p.Iy * 0.2, 1e-15);
  EXPECT_NEAR(w[3], p.Iz * (0.5 - 0.05), 1e-15);
  d.wind_is_force = true;  // newtons, not m/s²
  EXPECT_NEAR(needed_wrench(p, Vec3::Zero(), Vec3::Zero(), 0.0, d)[0],
              (p.mass * Vec3(0, 0, p.g) - Vec3(0.3, 0.0, -0.4)).norm(), 1e-12);
}

TEST(FeasibilityTest, ASaggingBatterysLimitScalesTheCapacity) {
  WrenchCapacity c(airframe(), kMax);
  c.set_thrust_max(0.5 * kMax);
  EXPECT_NEAR(c.check(hover(1.6)).capacity, 24.0 / (1.6 * kG), 1e-12);
  c.set_thrust_max(kMax);
  EXPECT_NEAR(c.check(hover(1.6)).capacity, 48.0 / (1.6 * kG), 1e-12);
}

TEST(FeasibilityTest, TheCoaxialInterferenceTakesItsShareOfTheThrust) {
  // At equal commands an upper rotor gives k_u, a lower one k_l of its command's thrust: all eight
  // at 6 N give 4 · 6 (k_u + k_l) with zero torques (the yaw row sees the commands, which cancel): 39.4 N.
  const PairFactors f = pair_factors({1.0, 1.0}, CoaxialPairParams{});
  Thrusts k;
  for (int j = 0; j < kRotors; ++j) k[j] = is_upper_rotor(j) ? f.thrust.upper : f.thrust.lower;
  const Effectiveness a = air_effectiveness(airframe(), k);
  EXPECT_EQ(a.row(3), airframe().row(3));
  const double most = 4 * kMax * (f.thrust.upper + f.thrust.lower);
  EXPECT_NEAR(most, 39.44, 0.01);
  EXPECT_NEAR(check_wrench(a, Thrusts::Ones(), kMax, hover(4.2)).capacity, most / (4.2 * kG), 1e-12);
  // 4.2 kg (41.2 N): the isolated rotors' 48 N would hold it, the pairs' cannot.
  EXPECT_TRUE(check_wrench(airframe(), Thrusts::Ones(), kMax, hover(4.2)).feasible());
  EXPECT_FALSE(check_wrench(a, Thrusts::Ones(), kMax, hover(4.2)).feasible());
}

}  // namespace
}  // namespace octosim::sim
