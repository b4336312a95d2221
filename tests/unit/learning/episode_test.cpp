#include <gtest/gtest.h>

#include <cmath>

#include "learning_test_util.hpp"

namespace octosim::learning {
namespace {

using nlohmann::json;
using testing::calm_hover;
using testing::One;
using testing::setup;

constexpr double kMass = 1.6, kG = 9.81, kK3 = 6.3540e-4;  // the paper's plant (plant_params.hpp)

TEST(Episode, ZeroThrustFallsAsTheDraggedFreeFall) {
  // z̈ = −K3/m ż − g from rest: ż(t) = −(g m / K3)(1 − e^{−K3 t / m}).
  One v(setup(calm_hover(50.0), {{"control_steps", 100}, {"termination", {{"max_position_error", 1e6}}}}), 1);
  for (int k = 0; k < 10; ++k) v.step(std::vector<double>(8, 0.0));
  const double t = 1.0, tau = kMass / kK3;
  const double dz = -kG * tau * (1.0 - std::exp(-t / tau));
  const double z = 50.0 - kG * tau * (t - tau * (1.0 - std::exp(-t / tau)));
  EXPECT_NEAR(v.state()[sim::kDz], dz, 1e-9);
  EXPECT_NEAR(v.state()[sim::kZ], z, 1e-8);
  EXPECT_FALSE(v.terminated());
}

TEST(Episode, TheHoverThrustHoldsTheNominalPlantStill) {
  // At hover each of the eight rotors carries m g / 8 (A's thrust row sums them; no moment).
  One v(setup(calm_hover(2.0), {}), 1);
  for (int k = 0; k < 100; ++k) v.step(std::vector<double>(8, kMass * kG / 8.0));
  EXPECT_NEAR(v.state()[sim::kZ], 2.0, 1e-9);
  for (int i : {sim::kX, sim::kY, sim::kDz, sim::kPhi, sim::kTheta, sim::kPsi})
    EXPECT_NEAR(v.state()[i], 0.0, 1e-12) << sim::kStateNames[i];
  // The observation: the state, then the error to the hover target (0, 0, 1.5, 0) once it is reached.
  EXPECT_NEAR(v.obs()[sim::kZ], 2.0, 1e-9);
  EXPECT_NEAR(v.obs()[14], 0.5, 1e-9);
  EXPECT_FALSE(v.terminated());
  EXPECT_FALSE(v.truncated());
}

TEST(Episode, TruncatesAfterMaxEpisodeSteps) {
  One v(setup(calm_hover(2.0), {{"termination", {{"max_episode_steps", 5}}}}), 1);
  for (int k = 0; k < 4; ++k) {
    v.step(std::vector<double>(8, kMass * kG / 8.0));
    EXPECT_FALSE(v.truncated()) << k;
  }
  v.step(std::vector<double>(8, kMass * kG / 8.0));
  EXPECT_TRUE(v.truncated());
  EXPECT_FALSE(v.terminated());
  EXPECT_STREQ(v.batch.episode(0).reason(), "truncated");
}

TEST(Episode, TerminatesOnTheGround) {
  One v(setup(calm_hover(0.5), {}), 1);
  int k = 0;
  while (!v.terminated() && k < 100) {
    v.step(std::vector<double>(8, 0.0));
    ++k;
  }
  ASSERT_TRUE(v.terminated());
  EXPECT_STREQ(v.batch.episode(0).reason(), "ground");
  // Free fall from 0.5 m takes sqrt(2 h / g) = 0.32 s: the 32nd or 33rd step of 10 ms.
  EXPECT_GE(k, 32);
  EXPECT_LE(k, 33);
  // Without `ground` the contact holds it instead.
  One w(setup(calm_hover(0.5), {{"termination", {{"ground", false}}}}), 1);
  for (int i = 0; i < 100; ++i) w.step(std::vector<double>(8, 0.0));
  EXPECT_FALSE(w.terminated());
  EXPECT_EQ(w.state()[sim::kZ], 0.0);
}

TEST(Episode, TerminatesOnTiltAndOnPositionError) {
  // More thrust on one side: rotors 1, 2 and 7, 8 against 3..6 rolls or pitches it over.
  std::vector<double> lopsided(8, kMass * kG / 8.0);
  for (int j : {0, 1, 6, 7}) lopsided[static_cast<std::size_t>(j)] += 0.5;
  One v(setup(calm_hover(1.5), {{"termination", {{"max_tilt", 0.3}}}}), 1);
  int k = 0;
  while (!v.terminated() && k < 200) v.step(lopsided), ++k;
  ASSERT_TRUE(v.terminated());
  EXPECT_STREQ(v.batch.episode(0).reason(), "tilt");
  const double tilt = std::acos(std::cos(v.state()[sim::kPhi]) * std::cos(v.state()[sim::kTheta]));
  EXPECT_GT(tilt, 0.3);
  EXPECT_LT(tilt, 0.45);  // it ends on the step that passes the limit

  One p(setup(calm_hover(1.5), {{"termination", {{"max_position_error", 1.0}}}}), 1);
  k = 0;
  while (!p.terminated() && k < 200) p.step(std::vector<double>(8, 1.2 * kMass * kG / 8.0)), ++k;
  ASSERT_TRUE(p.terminated());
  EXPECT_STREQ(p.batch.episode(0).reason(), "position error");
  EXPECT_GT(k, 10);
  EXPECT_GT(p.state()[sim::kZ] - 1.5, 1.0);
}

TEST(Episode, TheRewardIsTheWeightedSumItDocuments) {
  const json weights = {{"alive", 2.0}, {"position", 3.0}, {"velocity", 0.0}, {"attitude", 0.0},
                        {"yaw", 0.0},   {"rates", 0.0},    {"effort", 5.0},   {"change", 7.0}};
  One v(setup(calm_hover(2.0), {{"reward", weights}}), 1);
  const double f = kMass * kG / 8.0, fmax = 6.0;
  v.step(std::vector<double>(8, f));
  // 0.5 m above the target; every rotor at f, changed from 0 at the first step.
  const double frac = f / fmax;
  EXPECT_NEAR(v.reward(), 2.0 - 3.0 * 0.25 - 5.0 * frac * frac - 7.0 * frac * frac, 1e-9);
  v.step(std::vector<double>(8, f));
  EXPECT_NEAR(v.reward(), 2.0 - 3.0 * 0.25 - 5.0 * frac * frac, 1e-9);
}

TEST(Episode, TheAttitudeLevelReachesTheCommandedTilt) {
  One v(setup(calm_hover(20.0), {{"action", "attitude"}, {"termination", {{"max_position_error", 1e3}}}}), 1);
  const std::vector<double> a{kMass * kG / (std::cos(0.1) * std::cos(0.05)), 0.1, -0.05, 0.2};
  for (int k = 0; k < 300; ++k) v.step(a);  // 3 s
  EXPECT_NEAR(v.state()[sim::kPhi], 0.1, 0.01);
  EXPECT_NEAR(v.state()[sim::kTheta], -0.05, 0.01);
  EXPECT_NEAR(v.state()[sim::kPsi], 0.2, 0.02);
  EXPECT_NEAR(v.state()[sim::kDz], 0.0, 0.1);  // the collective thrust holds its height within a little
}

TEST(Episode, ThePositionLevelFliesTheCascadeToTheSetpoint) {
  One v(setup(calm_hover(1.0), {{"action", "position"}, {"termination", {{"max_episode_steps", 100000}}}}),
        1);
  for (int k = 0; k < 1500; ++k) v.step({0.5, -0.5, 1.5, 0.0});  // 15 s
  EXPECT_NEAR(v.state()[sim::kX], 0.5, 0.05);
  EXPECT_NEAR(v.state()[sim::kY], -0.5, 0.05);
  EXPECT_NEAR(v.state()[sim::kZ], 1.5, 0.05);
}

}  // namespace
}  // namespace octosim::learning

namespace octosim::learning {
namespace {

TEST(Episode, ActionsAreClippedToTheActionSpace) {
  // 100 N and NaN fly as thrust_max (6 N) and 0 N: bit for bit the clipped action's flight.
  const auto s = testing::setup(testing::calm_hover(10.0), {{"termination", {{"max_position_error", 1e3}}}});
  testing::One wild(s, 1), tame(s, 1);
  std::vector<double> a(8, 100.0), b(8, 6.0);
  a[3] = std::nan("");
  b[3] = 0.0;
  for (int k = 0; k < 20; ++k) {
    wild.step(a);
    tame.step(b);
  }
  for (int i = 0; i < 16; ++i) EXPECT_EQ(wild.obs()[i], tame.obs()[i]) << i;
  EXPECT_NE(wild.obs()[sim::kZ], 10.0);
}

}  // namespace
}  // namespace octosim::learning
