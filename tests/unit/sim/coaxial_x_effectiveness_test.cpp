#include "sim/coaxial_x_effectiveness.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

namespace octosim::sim {
namespace {

constexpr double kArm = 0.23;
constexpr double kKappa = 3.2320e-7 / 2.9842e-5;

// The body wrench of the rotor thrusts, from first principles: each rotor at r_j pushes F_j
// along body Z; its reaction torque is −spin_j κ F_j about Z (drag opposes the rotor's spin).
Vec4 wrench_from_geometry(const Thrusts& f) {
  Vec4 w = Vec4::Zero();
  const auto geo = coaxial_x_geometry(kArm);
  for (int j = 0; j < kRotors; ++j) {
    const Eigen::Vector3d r(geo[j].x, geo[j].y, 0.0);
    const Eigen::Vector3d tau = r.cross(Eigen::Vector3d(0, 0, f[j]));
    w[0] += f[j];
    w[1] += tau.x();
    w[2] += tau.y();
    w[3] += -geo[j].spin * kKappa * f[j];
  }
  return w;
}

TEST(CoaxialXEffectivenessTest, RowsMatchEq49AndGeometry) {
  const Effectiveness a = coaxial_x_effectiveness(kArm, kKappa);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 6.0);
  for (int trial = 0; trial < 100; ++trial) {
    Thrusts f;
    for (int j = 0; j < kRotors; ++j) f[j] = u(rng);
    const Vec4 expected = wrench_from_geometry(f);
    const Vec4 got = a * f;
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(got[i], expected[i], 1e-12);
  }
}

TEST(CoaxialXEffectivenessTest, RowsAreMutuallyOrthogonal) {
  const Effectiveness a = coaxial_x_effectiveness(kArm, kKappa);
  const Eigen::Matrix4d aat = a * a.transpose();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      if (i != j) {
        EXPECT_NEAR(aat(i, j), 0.0, 1e-15);
      }
    }
}

TEST(CoaxialXEffectivenessTest, CoaxialPairsShareAnArmAndSpinOppositely) {
  const auto geo = coaxial_x_geometry(kArm);
  for (int arm = 0; arm < 4; ++arm) {
    EXPECT_DOUBLE_EQ(geo[2 * arm].x, geo[2 * arm + 1].x);
    EXPECT_DOUBLE_EQ(geo[2 * arm].y, geo[2 * arm + 1].y);
    EXPECT_EQ(geo[2 * arm].spin, -geo[2 * arm + 1].spin);
  }
  // Rotors 2, 3, 6, 7 spin CW (§2).
  for (int j : {1, 2, 5, 6}) EXPECT_EQ(geo[j].spin, -1);
}

TEST(CoaxialXEffectivenessTest, ResidualRotorSpeedSignsFollowTheSpinTable) {
  const double b = 2.9842e-5;
  Thrusts f = Thrusts::Zero();
  f[1] = b * 100.0 * 100.0;  // rotor 2 (CW) at 100 rad/s
  EXPECT_NEAR(residual_rotor_speed(f, b), 100.0, 1e-9);
  f[1] = 0.0;
  f[0] = b * 50.0 * 50.0;  // rotor 1 (CCW) at 50 rad/s
  EXPECT_NEAR(residual_rotor_speed(f, b), -50.0, 1e-9);
}

}  // namespace
}  // namespace octosim::sim
