// The least-power split with the coaxial interference, in command space (sim/coaxial_split.hpp):
// the wrench the plant produces held, checked against a brute-force search over the pairs' splits.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/coaxial_split.hpp"
#include "sim/thrust_allocator.hpp"

namespace octosim::sim {
namespace {

const Effectiveness& paper_a() {
  static const Effectiveness a = coaxial_x_effectiveness(0.23, 3.2320e-7 / 2.9842e-5);
  return a;
}

double power_of(const Thrusts& f) {  // Σ F^1.5: the closure gives a command its isolated power
  return split_cost(f, Thrusts::Ones());
}

// The commands of pair k carrying `total` with the share σ on its lower rotor.
void set_pair(Thrusts& f, int k, double total, double sigma, const CoaxialPairParams& p) {
  Thrusts t = Thrusts::Zero();
  t[2 * k] = total * (1.0 - sigma);
  t[2 * k + 1] = total * sigma;
  const Thrusts c = coaxial_commands(t, p);
  f[2 * k] = c[2 * k];
  f[2 * k + 1] = c[2 * k + 1];
}

// The brute force: each pair keeps the thrust the allocator's commands give it; the shares of
// pairs 1-3 on a grid (refined six times around the best point), pair 4's found by bisection
// so that u6 is the allocator's (its command difference falls as its lower share grows).
Thrusts brute_force(const Thrusts& f0, const CoaxialPairParams& p, double hi) {
  std::array<double, 4> total{};
  for (int k = 0; k < 4; ++k) {
    const PairFactors fac = pair_factors({f0[2 * k], f0[2 * k + 1]}, p);
    total[k] = f0[2 * k] * fac.thrust.upper + f0[2 * k + 1] * fac.thrust.lower;
  }
  const double yaw = paper_a().row(3).dot(f0);
  Thrusts best = f0;
  double best_cost = power_of(f0);
  Eigen::Vector3d centre(0.5, 0.5, 0.5);
  double span = 1.0;
  constexpr int kGrid = 17;
  for (int pass = 0; pass < 7; ++pass) {
    Eigen::Vector3d next = centre;
    for (int i0 = 0; i0 < kGrid; ++i0)
      for (int i1 = 0; i1 < kGrid; ++i1)
        for (int i2 = 0; i2 < kGrid; ++i2) {
          const Eigen::Vector3d s =
              centre + span * (Eigen::Vector3d(i0, i1, i2) / (kGrid - 1) - Eigen::Vector3d::Constant(0.5));
          if (s.minCoeff() <= 0.0 || s.maxCoeff() >= 1.0) continue;
          Thrusts f = Thrusts::Zero();
          for (int k = 0; k < 3; ++k) set_pair(f, k, total[k], s[k], p);
          double lo = 1e-9, up = 1.0 - 1e-9;
          for (int it = 0; it < 55; ++it) {
            const double mid = 0.5 * (lo + up);
            set_pair(f, 3, total[3], mid, p);
            const double over = paper_a().row(3).dot(f) - yaw;
            // b_4 > 0 (rotor 7 CW): a larger share lowers F_7 − F_8 and the yaw.
            ((paper_a()(3, 6) > 0) == (over > 0) ? lo : up) = mid;
          }
          set_pair(f, 3, total[3], 0.5 * (lo + up), p);
          if (f.maxCoeff() > hi) continue;
          const double c = power_of(f);
          if (c < best_cost) best_cost = c, best = f, next = s;
        }
    centre = next;
    span *= 4.0 / (kGrid - 1);
  }
  return best;
}

void expect_optimal(const Thrusts& f0, double hi) {
  const CoaxialPairParams p;
  const SplitResult r = min_power_split_coaxial(paper_a(), Thrusts::Ones(), f0, p, hi);
  ASSERT_TRUE(r.converged) << "F0 = " << f0.transpose();
  EXPECT_LE(r.iterations, 8);
  // The wrench the plant produces is the allocator's, to round-off.
  const Vec4 w0 = coaxial_wrench(paper_a(), f0, p), w = coaxial_wrench(paper_a(), r.thrust, p);
  EXPECT_LT(((w - w0).array() / Vec4(1, 0.1, 0.1, 0.01).array()).abs().maxCoeff(), 1e-11)
      << (w - w0).transpose();
  EXPECT_GE(r.thrust.minCoeff(), 0.0);
  EXPECT_LE(r.thrust.maxCoeff(), hi);
  const Thrusts b = brute_force(f0, p, hi);
  const double ours = power_of(r.thrust), theirs = power_of(b);
  EXPECT_LE(ours, theirs * (1 + 1e-12)) << "brute " << b.transpose() << "\nours " << r.thrust.transpose();
  EXPECT_LT((r.thrust - b).cwiseAbs().maxCoeff(), 1e-3)
      << "ours " << r.thrust.transpose() << "\nbrute " << b.transpose();
  EXPECT_LE(ours, power_of(f0));
}

TEST(CoaxialSplitCommandTest, CommandsInvertTheClosure) {
  const CoaxialPairParams p;
  Thrusts t;
  t << 2.0, 1.5, 1.0, 3.0, 0.7, 0.7, 4.0, 0.1;
  const Thrusts f = coaxial_commands(t, p);
  for (int j = 0; j < kRotors; j += 2) {
    const PairFactors fac = pair_factors({f[j], f[j + 1]}, p);
    EXPECT_NEAR(f[j] * fac.thrust.upper, t[j], 1e-12);
    EXPECT_NEAR(f[j + 1] * fac.thrust.lower, t[j + 1], 1e-12);
  }
  // The closure: each command's isolated power is its rotor's induced power in the pair.
  const Thrusts k = coaxial_kappa(t, p);
  for (int j = 0; j < kRotors; ++j) EXPECT_NEAR(k[j] * std::pow(t[j], 1.5), std::pow(f[j], 1.5), 1e-12);
}

TEST(CoaxialSplitCommandTest, EqualCommandsMatchBruteForce) {
  ThrustAllocator alloc(paper_a(), 6.0);
  const Thrusts f0 = alloc.allocate(Vec4(1.6 * 9.81 / 0.8, 0, 0, 0)).thrust;  // equal commands
  expect_optimal(f0, 6.0);
  // Under the closure a pair's power is nearly flat in its split near equal commands: the least
  // power is below the equal split's, by little.
  const SplitResult r = min_power_split_coaxial(paper_a(), Thrusts::Ones(), f0, CoaxialPairParams{}, 6.0);
  EXPECT_LT(power_of(r.thrust), power_of(f0));
  EXPECT_GT(power_of(r.thrust), 0.999 * power_of(f0));
}

TEST(CoaxialSplitCommandTest, ManoeuvresMatchBruteForce) {
  ThrustAllocator alloc(paper_a(), 6.0);
  expect_optimal(alloc.allocate(Vec4(15.7, 0.3, -0.2, 0.01)).thrust, 6.0);
  expect_optimal(alloc.allocate(Vec4(20.0, -0.5, 0.6, -0.02)).thrust, 6.0);
  expect_optimal(alloc.allocate(Vec4(12.0, 0.1, 0.4, 0.03)).thrust, 6.0);
}

TEST(CoaxialSplitCommandTest, AllocatorWithThePriorMatchesBruteForceAndSavesMore) {
  // Told the lower rotors' factor, the minimum norm gives them less command: dearer than equal
  // (0.1 % here, a hundred times the equal commands' gap).
  const PairFactors f = pair_factors({1.0, 1.0}, CoaxialPairParams{});
  Thrusts prior;
  for (int j = 0; j < kRotors; ++j) prior[j] = is_upper_rotor(j) ? f.thrust.upper : f.thrust.lower;
  ThrustAllocator alloc(paper_a(), 6.0);
  alloc.set_effectiveness_prior(prior);
  const Thrusts f0 = alloc.allocate(Vec4(15.7, 0.2, -0.1, 0.01)).thrust;
  expect_optimal(f0, 6.0);
  const SplitResult r = min_power_split_coaxial(paper_a(), Thrusts::Ones(), f0, CoaxialPairParams{}, 6.0);
  EXPECT_LT(power_of(r.thrust), (1 - 5e-4) * power_of(f0));
}

TEST(CoaxialSplitCommandTest, PairWithAKnownFaultIsHeld) {
  ThrustAllocator alloc(paper_a(), 6.0);
  alloc.set_known_effectiveness(2, 0.5);
  const Thrusts f0 = alloc.allocate(Vec4(15.7, 0.1, 0.0, 0.0)).thrust;
  const SplitResult r =
      min_power_split_coaxial(paper_a(), alloc.known_effectiveness(), f0, CoaxialPairParams{}, 6.0);
  ASSERT_TRUE(r.converged);
  EXPECT_EQ(r.thrust[2], f0[2]);
  EXPECT_EQ(r.thrust[3], f0[3]);
  EXPECT_NE(r.thrust[0], f0[0]);
}

TEST(CoaxialSplitCommandTest, KeepsTheAllocatorsCommandsPastTheLimit) {
  ThrustAllocator alloc(paper_a(), 6.0);
  const Thrusts f0 = alloc.allocate(Vec4(15.7, 0.0, 0.0, 0.0)).thrust;
  // A limit just above the equal commands: the least-power split would put one rotor over it.
  const SplitResult r = min_power_split_coaxial(paper_a(), Thrusts::Ones(), f0, CoaxialPairParams{},
                                                f0.maxCoeff() * (1 + 1e-9));
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.thrust, f0);
}

}  // namespace
}  // namespace octosim::sim
