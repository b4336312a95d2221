// The rotor-speed model (plant.rotor_model = speed) and the ESC hold against hand-derived steps:
// a first-order lag reaches 1 − e⁻¹ of a step at t = τ, a rate limit makes a ramp of its slope,
// the speed command is clamped to [Ω_min, Ω_max], thrust is b Ω² at equilibrium, a hovering
// vehicle stays put, and a command between ESC ticks waits for the next tick.
#include "sim/rotor_speed.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/esc.hpp"
#include "sim/octorotor_plant.hpp"

namespace octosim::sim {
namespace {

struct NoDisturbance final : DisturbanceSource {
  DisturbanceSample at(double) const override { return {}; }
};

class RotorSpeedTest : public ::testing::Test {
 protected:
  RotorSpeedTest() {
    p.rotor_model = RotorModel::speed;
    p.rotor_tau = 0.03;
  }
  PlantParams p;
  OctorotorPlant plant{p};
  NoDisturbance none;
  Thrusts healthy = Thrusts::Ones();

  /// Flies `steps` RK4 steps of h from rotor speeds omega0 under the constant command `f` [N].
  PlantState fly(double omega0, const Thrusts& f, int steps, double h) const {
    PlantState s = PlantState::Zero();
    s[kZ] = 10.0;
    s.tail<kRotors>().setConstant(omega0);
    for (int k = 0; k < steps; ++k) s = plant.step(k * h, h, s, f, healthy, p, none);
    return s;
  }
  double thrust_for(double omega) const { return p.lift * omega * omega; }
};

TEST_F(RotorSpeedTest, FirstOrderStepReachesOneMinusInverseEAtTau) {
  const double w0 = 100.0, w1 = 300.0;
  const int n = 300;  // h = τ / n
  const PlantState s = fly(w0, Thrusts::Constant(thrust_for(w1)), n, p.rotor_tau / n);
  const double want = w0 + (w1 - w0) * (1.0 - std::exp(-1.0));
  for (int j = 0; j < kRotors; ++j) EXPECT_NEAR(s[kRigidBodyStates + j], want, 1e-9) << "rotor " << j + 1;
  // and the thrust it gives is b Ω² of that speed, not a lag of the thrust
  const Thrusts f = plant.applied_thrust(s, Thrusts::Constant(thrust_for(w1)), healthy, p);
  EXPECT_NEAR(f[0], thrust_for(want), 2.0 * p.lift * want * 1e-9);  // dF = 2 b Ω dΩ
}

TEST_F(RotorSpeedTest, RateLimitMakesARampOfItsSlope) {
  p.omega_rate_max = 2000.0;  // the lag alone would start at (400 − 0) / 0.03 = 13 333 rad/s²
  const Thrusts f = Thrusts::Constant(thrust_for(400.0));
  const double h = 0.001;
  // The ramp lasts while (Ω_c − Ω) / τ > 2000, i.e. up to Ω = 340 rad/s (t = 0.17 s).
  for (int k : {1, 10, 50, 100, 160}) {
    const PlantState s = fly(0.0, f, k, h);
    EXPECT_NEAR(s[kRigidBodyStates], 2000.0 * k * h, 1e-9) << "after " << k << " steps";
  }
  const PlantState late = fly(0.0, f, 2000, h);  // then the lag takes it the rest of the way
  EXPECT_NEAR(late[kRigidBodyStates + 3], 400.0, 1e-6);
}

TEST_F(RotorSpeedTest, SpeedCommandIsClampedToIdleAndTopSpeed) {
  p.omega_min = 50.0;
  p.omega_max = 400.0;
  Thrusts f;
  f << 0.0, -1.0, thrust_for(30.0), thrust_for(200.0), thrust_for(400.0), thrust_for(500.0), 100.0, 1e-9;
  const Thrusts w = speed_command(f, p);
  const double want[kRotors] = {50.0, 50.0, 50.0, 200.0, 400.0, 400.0, 400.0, 50.0};
  for (int j = 0; j < kRotors; ++j) EXPECT_NEAR(w[j], want[j], 1e-9) << "rotor " << j + 1;
  // The rotor settles at the clamped speed, and gives b Ω² of it.
  const PlantState s = fly(0.0, f, 1000, 0.001);
  const Thrusts applied = plant.applied_thrust(s, f, healthy, p);
  for (int j = 0; j < kRotors; ++j) {
    EXPECT_NEAR(s[kRigidBodyStates + j], want[j], 1e-9) << "rotor " << j + 1;
    EXPECT_NEAR(applied[j], thrust_for(want[j]), 1e-9) << "rotor " << j + 1;
  }
}

TEST_F(RotorSpeedTest, ThrustIsBOmegaSquaredAtEquilibrium) {
  Thrusts f;
  f << 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.5;
  PlantState s = PlantState::Zero();
  s.tail<kRotors>() = speed_command(f, p);
  const PlantState d = plant.derivative(s, f, healthy, p, {});
  Thrusts lambda = healthy;
  lambda[2] = 0.4;
  const Thrusts applied = plant.applied_thrust(s, f, lambda, p);
  for (int j = 0; j < kRotors; ++j) {
    EXPECT_EQ(d[kRigidBodyStates + j], 0.0) << "rotor " << j + 1;  // Ω_c − Ω = 0 exactly
    EXPECT_NEAR(applied[j], lambda[j] * f[j], 1e-14 * f[j]) << "rotor " << j + 1;
  }
}

TEST_F(RotorSpeedTest, HoverIsAnEquilibriumWithTheModelOn) {
  p.omega_min = 0.15 * std::sqrt(p.thrust_max / p.lift);
  p.omega_max = std::sqrt(p.thrust_max / p.lift);
  p.omega_rate_max = 5000.0;
  const Thrusts f = Thrusts::Constant(p.mass * p.g / kRotors);
  PlantState s = PlantState::Zero();
  s[kZ] = 2.0;
  s.tail<kRotors>().setConstant(speed_for_thrust(f[0], p));
  const PlantState d = plant.derivative(s, f, healthy, p, {});
  for (int i = 0; i < kStates; ++i) EXPECT_NEAR(d[i], 0.0, 1e-12) << "state " << i;
  PlantState after = s;
  for (int k = 0; k < 1000; ++k) after = plant.step(k * 1e-3, 1e-3, after, f, healthy, p, none);
  EXPECT_NEAR(after[kZ], 2.0, 1e-9);  // one second later, still there
  EXPECT_NEAR(after[kDz], 0.0, 1e-9);
}

TEST_F(RotorSpeedTest, WithoutLagOrLimitsTheSpeedModelIsTheThrustPath) {
  p.rotor_tau = 0.0;
  PlantParams old = p;
  old.rotor_model = RotorModel::thrust;
  Thrusts f;
  f << 0.3, 1.1, 2.2, 0.0, 3.3, 4.4, 5.5, 6.0;
  PlantState s = PlantState::Zero();
  s[kZ] = 1.0;
  s[kDphi] = 0.2;
  PlantState a = s, b = s;
  for (int k = 0; k < 200; ++k) {
    a = plant.step(k * 1e-3, 1e-3, a, f, healthy, old, none);
    b = plant.step(k * 1e-3, 1e-3, b, f, healthy, p, none);
  }
  for (int i = 0; i < kStates; ++i) EXPECT_NEAR(b[i], a[i], 1e-12 * (1.0 + std::abs(a[i]))) << "state " << i;
  const Thrusts fa = plant.applied_thrust(a, f, healthy, old);
  const Thrusts fb = plant.applied_thrust(b, f, healthy, p);
  for (int j = 0; j < kRotors; ++j) EXPECT_NEAR(fb[j], fa[j], 4e-16 * (1.0 + fa[j])) << "rotor " << j + 1;
}

TEST(EscTest, ACommandBetweenTicksWaitsForTheNextTick) {
  Esc esc(400.0);  // ticks every 2.5 ms
  const Thrusts a = Thrusts::Constant(1.0), b = Thrusts::Constant(2.0), c = Thrusts::Constant(3.0);
  double t = 0.0;
  const double h = 0.0005;         // plant steps: t summed as the simulation does, a little off the ticks
  EXPECT_EQ(esc.update(t, a), a);  // the first step takes the command
  for (int k = 1; k < 5; ++k) {
    t += h;
    EXPECT_EQ(esc.update(t, b), a) << "step " << k << " (t = " << t << " s) is before the tick at 2.5 ms";
  }
  t += h;  // 2.5 ms: the tick
  EXPECT_EQ(esc.update(t, b), b);
  t += h;
  EXPECT_EQ(esc.update(t, c), b);
}

TEST(EscTest, ARateOffTheGridTakesTheFirstStepAfterEachTick) {
  Esc esc(400.0);
  const Thrusts a = Thrusts::Constant(1.0), b = Thrusts::Constant(2.0);
  EXPECT_EQ(esc.update(0.0, a), a);
  EXPECT_EQ(esc.update(0.001, b), a);
  EXPECT_EQ(esc.update(0.002, b), a);
  EXPECT_EQ(esc.update(0.003, b), b);  // the tick at 2.5 ms is taken at the 3 ms step
  EXPECT_EQ(esc.update(0.004, a), b);
  EXPECT_EQ(esc.update(0.005, a), a);  // 5 ms
}

TEST(EscTest, NoRateIsNoHold) {
  Esc esc(0.0);
  EXPECT_FALSE(esc.holds());
  EXPECT_EQ(esc.update(0.0, Thrusts::Constant(1.0)), Thrusts::Constant(1.0));
  EXPECT_EQ(esc.update(1e-4, Thrusts::Constant(2.0)), Thrusts::Constant(2.0));
}

}  // namespace
}  // namespace octosim::sim
