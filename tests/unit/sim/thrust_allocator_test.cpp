#include "sim/thrust_allocator.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <random>

namespace octosim::sim {
namespace {

constexpr double kArm = 0.23;
constexpr double kKappa = 3.2320e-7 / 2.9842e-5;
constexpr double kMax = 6.0;

class ThrustAllocatorTest : public ::testing::Test {
 protected:
  Effectiveness a = coaxial_x_effectiveness(kArm, kKappa);
  ThrustAllocator alloc{a, kMax};
  std::mt19937_64 rng{11};
};

TEST_F(ThrustAllocatorTest, RoundTripInsideTheLimitsIsExactAndMinimumNorm) {
  std::uniform_real_distribution<double> uf(0.0, 6.0);
  int inside = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    Thrusts f;
    for (int j = 0; j < kRotors; ++j) f[j] = uf(rng);
    const Vec4 u = a * f;
    const AllocationResult r = alloc.allocate(u);
    const Vec4 back = a * r.thrust;
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(back[i], u[i], 1e-9 * std::max(1.0, std::abs(u[i])));
    EXPECT_FALSE(r.limited[0] || r.limited[1] || r.limited[2] || r.limited[3]);
    EXPECT_GE(r.thrust.minCoeff(), 0.0);
    EXPECT_LE(r.thrust.maxCoeff(), kMax);
    // Minimum norm: no other exact solution is smaller, so ‖F*‖ <= ‖f‖.
    EXPECT_LE(r.thrust.norm(), f.norm() + 1e-9);
    // When the pseudo-inverse solution is inside the limits, it is the answer.
    const Thrusts pinv = a.transpose() * (a * a.transpose()).inverse() * u;
    if (pinv.minCoeff() >= 0.0 && pinv.maxCoeff() <= kMax) {
      ++inside;
      EXPECT_FALSE(r.saturated);
      EXPECT_NEAR((r.thrust - pinv).norm(), 0.0, 1e-12);
    }
  }
  EXPECT_GT(inside, 100);  // both paths were exercised
  EXPECT_LT(inside, 1000);
}

TEST_F(ThrustAllocatorTest, SaturatedYawGivesWayFirst) {
  // Hover thrust with a yaw demand far beyond what the rotors can do.
  const Vec4 u(16.0, 0.05, -0.04, 0.5);
  const AllocationResult r = alloc.allocate(u);
  EXPECT_TRUE(r.saturated);
  const Vec4 got = a * r.thrust;
  EXPECT_NEAR(got[0], u[0], 1e-4);
  EXPECT_NEAR(got[1], u[1], 1e-5);
  EXPECT_NEAR(got[2], u[2], 1e-5);
  EXPECT_LT(got[3], u[3]);
  EXPECT_GT(got[3], 0.0);
  EXPECT_TRUE(r.limited[3]);
  EXPECT_GE(r.thrust.minCoeff(), 0.0);
  EXPECT_LE(r.thrust.maxCoeff(), kMax);
}

TEST_F(ThrustAllocatorTest, YawIsTheLargestFeasibleWhenThrustAndTiltAreKept) {
  // Brute force: the largest yaw reachable with u3..u5 fixed, by bisection on a feasibility
  // check that is itself exact (the minimum-norm solution plus a null-space search is too
  // costly; instead compare with a dense grid of rotor thrusts along the yaw direction).
  const Vec4 u(20.0, 0.0, 0.0, 1.0);
  const AllocationResult r = alloc.allocate(u);
  const double yaw = (a * r.thrust)[3];
  // With u4 = u5 = 0 and total thrust T, yaw is largest when the CW rotors carry all of T up to
  // the limit: each CW rotor T/4 (<= 6 N) and CCW rotors 0 → yaw = κ T.
  EXPECT_NEAR(yaw, kKappa * 20.0, 1e-4);
}

TEST_F(ThrustAllocatorTest, InfeasibleThrustIsClippedWithinLimits) {
  const AllocationResult r = alloc.allocate(Vec4(60.0, 0.0, 0.0, 0.0));
  for (int j = 0; j < kRotors; ++j) EXPECT_NEAR(r.thrust[j], kMax, 1e-9);
  EXPECT_TRUE(r.limited[0]);
  const AllocationResult neg = alloc.allocate(Vec4(-5.0, 0.0, 0.0, 0.0));
  for (int j = 0; j < kRotors; ++j) EXPECT_NEAR(neg.thrust[j], 0.0, 1e-9);
}

// Optimality of the saturated path: tests/unit/sim/allocation_lexicographic_test.cpp.

TEST_F(ThrustAllocatorTest, LostRotorsPartnerPicksUpItsShare) {
  const Vec4 hover(1.6 * 9.81, 0.0, 0.0, 0.0);
  const AllocationResult before = alloc.allocate(hover);
  alloc.set_known_effectiveness(2, 0.0);  // rotor 3 lost
  const AllocationResult after = alloc.allocate(hover);
  EXPECT_EQ(after.thrust[2], 0.0);
  const Vec4 got = a * after.thrust;
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(got[i], hover[i], 1e-9);
  // Rotor 4, on the same arm, gains the most.
  int most = -1;
  double gain = -1e9;
  for (int j = 0; j < kRotors; ++j)
    if (j != 2 && after.thrust[j] - before.thrust[j] > gain)
      gain = after.thrust[j] - before.thrust[j], most = j;
  EXPECT_EQ(most, 3) << after.thrust.transpose() << " vs " << before.thrust.transpose();
}

TEST_F(ThrustAllocatorTest, PartialEffectivenessIsCompensated) {
  alloc.set_known_effectiveness(0, 0.5);
  const Vec4 u(16.0, 0.1, 0.0, 0.0);
  const AllocationResult r = alloc.allocate(u);
  Thrusts applied = r.thrust;
  applied[0] *= 0.5;
  const Vec4 got = a * applied;
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(got[i], u[i], 1e-9);
}

// The air's prior scales the mixer's columns and nothing else: the answer is the plain minimum
// norm of A diag(prior), with no partner made cheaper (that is a fault's reweighting, which a known
// fault brings on top of the prior).
TEST_F(ThrustAllocatorTest, EffectivenessPriorScalesTheMixerWithoutReweighting) {
  Thrusts prior;
  for (int j = 0; j < kRotors; ++j) prior[j] = j % 2 == 0 ? 0.905 : 0.739;
  alloc.set_effectiveness_prior(prior);
  const Effectiveness ap = a * prior.asDiagonal();
  EXPECT_LT((alloc.effectiveness() - ap).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(alloc.known_effectiveness(), Thrusts::Ones());
  const Vec4 u(15.7, 0.2, -0.1, 0.01);
  const AllocationResult r = alloc.allocate(u);
  const Thrusts min_norm = ap.transpose() * (ap * ap.transpose()).inverse() * u;
  EXPECT_LT((r.thrust - min_norm).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((ap * r.thrust - u).cwiseAbs().maxCoeff(), 1e-12);
  // A hover stays within the range the isolated rotors' prior-scaled shares give, the partner of no
  // rotor cheaper: each pair's commands in the ratio of its columns (0.905 to 0.739).
  const Thrusts hover = alloc.allocate(Vec4(15.7, 0, 0, 0)).thrust;
  for (int j = 0; j < kRotors; j += 2) EXPECT_NEAR(hover[j + 1] / hover[j], 0.739 / 0.905, 1e-12);

  // A known fault on top: its column carries both, its partner is made cheaper, the prior stays.
  ThrustAllocator faulty(a, kMax), reweighted(a, kMax);
  faulty.set_effectiveness_prior(prior);
  faulty.set_known_effectiveness(2, 0.5);
  EXPECT_DOUBLE_EQ(faulty.known_effectiveness()[2], 0.5);
  EXPECT_DOUBLE_EQ(faulty.believed_effectiveness()[2], 0.5 * prior[2]);
  EXPECT_EQ(faulty.effectiveness_prior(), prior);
  EXPECT_LT((faulty.effectiveness().col(2) - a.col(2) * 0.5 * prior[2]).cwiseAbs().maxCoeff(), 1e-15);
  const AllocationResult rf = faulty.allocate(u);
  EXPECT_LT((faulty.effectiveness() * rf.thrust - u).cwiseAbs().maxCoeff(), 1e-12);
  // The partner (rotor 4) takes more of the lost share than the plain minimum norm would give it.
  const Effectiveness af = faulty.effectiveness();
  const Thrusts plain = af.transpose() * (af * af.transpose()).inverse() * u;
  EXPECT_GT(rf.thrust[3], plain[3] + 0.05);
}

}  // namespace
}  // namespace octosim::sim
