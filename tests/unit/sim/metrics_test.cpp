#include "sim/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace octosim::sim {
namespace {

TEST(MetricsAccumulatorTest, ConstantErrorGivesClosedForms) {
  const double dt = 0.01;
  MetricsAccumulator acc(dt, {});
  const Thrusts f = Thrusts::Constant(2.0);
  const int n = 1000;  // 10 s
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    acc.add({t,
             {0.1, 0, 0, 0, 0, 0},
             {0, 0, 0, 0, 0, 0},
             std::cos(k == 500 ? 0.05 : 0.01),
             &f,
             false,
             nullptr,
             0.0,
             150.0});
  }
  const Metrics m = acc.finish();
  EXPECT_NEAR(m.rmse[kMx], 0.1, 1e-12);
  EXPECT_NEAR(m.iae[kMx], 0.1 * 10.0, 1e-9);
  EXPECT_NEAR(m.ise[kMx], 0.01 * 10.0, 1e-9);
  EXPECT_NEAR(m.itae[kMx], 0.1 * dt * dt * (n - 1) * n / 2.0, 1e-9);
  EXPECT_NEAR(m.max_abs_error[kMx], 0.1, 1e-15);
  EXPECT_EQ(m.rmse[kMy], 0.0);
  EXPECT_NEAR(m.max_tilt, 0.05, 1e-9);  // the largest tilt, at one step
  EXPECT_DOUBLE_EQ(m.min_thrust, 2.0);
  EXPECT_DOUBLE_EQ(m.chattering, 0.0);
  EXPECT_NEAR(m.effort, 8 * 4.0 * 10.0, 1e-9);
  EXPECT_NEAR(m.energy, 150.0 * 10.0, 1e-9);  // 150 W for 10 s
  EXPECT_EQ(m.steps, n);
  EXPECT_FALSE(m.settling_time[kMx].has_value());
}

// A run that ends before a figure's window opens has no such figure: NaN (null in JSON), never
// a 0 that passes every threshold (a 5 s sweep once counted every flight a success).
TEST(MetricsAccumulatorTest, FiguresOfWindowsTheRunEndedBeforeAreNotMeasured) {
  const double dt = 0.01;
  for (const double duration : {0.5, 3.0, 5.0, 5.01}) {
    MetricsAccumulator acc(dt, {});
    const Thrusts f = Thrusts::Constant(2.0);
    for (int k = 0; k * dt < duration - 1e-9; ++k)
      acc.add({k * dt, {0.1, 0, 0, 0, 0, 0}, {0, 0, 0, 0, 0, 0}, 1.0, &f, false, nullptr, 0.0, 0.0});
    const Metrics m = acc.finish();
    EXPECT_NEAR(m.rmse[kMx], 0.1, 1e-12) << duration;
    const bool error_window = duration > kMaxErrorFrom, thrust_window = duration > kThrustWindowFrom;
    EXPECT_EQ(std::isnan(m.max_abs_error[kMx]), !error_window) << duration;
    if (error_window) {
      EXPECT_NEAR(m.max_abs_error[kMx], 0.1, 1e-15);
    }
    EXPECT_EQ(std::isnan(m.min_thrust), !thrust_window) << duration;
    EXPECT_EQ(std::isnan(m.max_thrust), !thrust_window) << duration;
  }
}

TEST(MetricsAccumulatorTest, PsiErrorIsWrapped) {
  MetricsAccumulator acc(0.01, {});
  const Thrusts f = Thrusts::Constant(2.0);
  acc.add({0.0, {0, 0, 0, 3.1, 0, 0}, {0, 0, 0, -3.1, 0, 0}, 0.0, &f, false});
  EXPECT_NEAR(acc.finish().rmse[kMpsi], 2 * M_PI - 6.2, 1e-12);
}

TEST(MetricsAccumulatorTest, ChatteringIsMeanAbsoluteThrustChange) {
  MetricsAccumulator acc(0.01, {});
  const Thrusts a = Thrusts::Constant(2.0), b = Thrusts::Constant(2.5);
  for (int k = 0; k < 5; ++k) acc.add({k * 0.01, {}, {}, 0.0, k % 2 ? &b : &a, k == 1});
  const Metrics m = acc.finish();
  EXPECT_NEAR(m.chattering, 0.5, 1e-15);  // every step changes every rotor by 0.5 N
  EXPECT_NEAR(m.saturation_fraction, 0.2, 1e-15);
}

TEST(MetricsAccumulatorTest, SettlingTimeAndOvershootOfAStep) {
  const double dt = 0.001;
  std::array<std::optional<StepInfo>, kRefAxes> steps{};
  steps[kRefZ] = StepInfo{1.0, 2.0, 0.0, 2.0};
  MetricsAccumulator acc(dt, steps);
  const Thrusts f = Thrusts::Constant(2.0);
  // z overshoots to 2.2 at t = 3, then is inside the 2 % band (±0.04) from t = 4 on.
  for (int k = 0; k < 6000; ++k) {
    const double t = k * dt;
    const double z = t < 1.0 ? 0.0 : t < 3.0 ? 1.1 * (t - 1.0) : t < 4.0 ? 2.2 - 0.2 * (t - 3.0) : 2.0;
    acc.add({t, {0, 0, z, 0, 0, 0}, {0, 0, 2.0, 0, 0, 0}, 0.0, &f, false});
  }
  const Metrics m = acc.finish();
  ASSERT_TRUE(m.settling_time[kMz].has_value());
  EXPECT_NEAR(*m.settling_time[kMz], 4.0 - 1.0 - 0.2,
              2e-3);  // last outside at 2.2 - 0.2(t-3) = 2.04 → t = 3.8
  EXPECT_NEAR(*m.overshoot[kMz], 0.1, 1e-3);
}

}  // namespace
}  // namespace octosim::sim
