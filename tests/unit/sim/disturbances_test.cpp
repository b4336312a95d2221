#include "sim/disturbances.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace octosim::sim {
namespace {

double eq88(double tau) {
  return 0.5 * std::sin(tau / 31) + 0.3 * std::sin(tau / 7) + 0.08 * std::sin(tau / 2) +
         0.056 * std::sin(tau / 11);
}

TEST(DisturbancesTest, PaperWindAtGivenTimes) {
  EXPECT_EQ(paper_wind(0.0), 0.0);
  EXPECT_EQ(paper_wind(14.999), 0.0);
  EXPECT_NEAR(paper_wind(15.0), eq88(-15.0), 1e-15);
  EXPECT_NEAR(paper_wind(30.0), 0.0, 1e-15);  // τ = 0
  EXPECT_NEAR(paper_wind(37.0), eq88(7.0), 1e-15);
  EXPECT_EQ(paper_wind(45.0), 0.0);  // half-open window [15, 45)
  EXPECT_EQ(paper_wind(50.0), 0.0);
  EXPECT_NEAR(paper_wind(65.0), 0.0, 1e-15);  // τ = t − 65
  EXPECT_NEAR(paper_wind(80.0), eq88(15.0), 1e-15);
  EXPECT_EQ(paper_wind(85.0), 0.0);
  // A worked value: at t = 37, τ = 7: 0.5 sin(7/31) + 0.3 sin 1 + 0.08 sin 3.5 + 0.056 sin(7/11).
  EXPECT_NEAR(paper_wind(37.0), 0.5 * 0.22387 + 0.3 * 0.841471 + 0.08 * -0.350783 + 0.056 * 0.594222, 2e-5);
}

TEST(DisturbancesTest, PaperTorqueIsATenthOfTheWind) {
  DisturbanceConfig c;
  c.wind = WindModel::paper;
  c.torque = TorqueModel::paper;
  const Disturbances d(c);
  const DisturbanceSample s = d.at(37.0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(s.wind[i], paper_wind(37.0));
    EXPECT_DOUBLE_EQ(s.torque[i], 0.1 * paper_wind(37.0));
  }
}

TEST(DisturbancesTest, ConstantWindAndGustWindows) {
  DisturbanceConfig c;
  c.wind = WindModel::constant;
  c.wind_accel = {0.0, 0.3, 0.0};
  c.wind_start = 5.0;
  c.gusts = {{10.0, 1.0, {0.5, 0.0, 0.0}}};
  const Disturbances d(c);
  EXPECT_EQ(d.at(4.9).wind[1], 0.0);
  EXPECT_EQ(d.at(5.0).wind[1], 0.3);
  EXPECT_EQ(d.at(9.99).gust[0], 0.0);
  EXPECT_EQ(d.at(10.0).gust[0], 0.5);
  EXPECT_EQ(d.at(10.99).gust[0], 0.5);
  EXPECT_EQ(d.at(11.0).gust[0], 0.0);
}

TEST(DisturbancesTest, NoneIsZero) {
  const Disturbances d(DisturbanceConfig{});
  const DisturbanceSample s = d.at(30.0);
  EXPECT_EQ(s.wind.norm() + s.torque.norm() + s.gust.norm(), 0.0);
}

}  // namespace
}  // namespace octosim::sim
