#include "sim/battery.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace octosim::sim {
namespace {

// The published curve at its ends and middle, by hand: OCV(1) = 3.685 + 0.2156 − 0.1178 + 0.3201
// (e^{−35} is nothing) = 4.1029 V; OCV(0) = 3.685 − 1.031 = 2.654 V; OCV(0.5) = −1.031 e^{−17.5}
// + 3.685 + 0.1078 − 0.02945 + 0.0400125 = 3.8033625 V.
TEST(BatteryTest, OpenCircuitCurveByHand) {
  EXPECT_NEAR(cell_open_circuit_voltage(1.0), 4.1029, 1e-12);
  EXPECT_NEAR(cell_open_circuit_voltage(0.0), 2.654, 1e-12);
  EXPECT_NEAR(cell_open_circuit_voltage(0.5), 3.8033625 - 1.031 * std::exp(-17.5), 1e-12);
  EXPECT_DOUBLE_EQ(cell_open_circuit_voltage(1.5), cell_open_circuit_voltage(1.0));
  for (double s = 0.0; s < 1.0; s += 0.01)  // discharging never raises the voltage
    EXPECT_LT(cell_open_circuit_voltage(s), cell_open_circuit_voltage(s + 0.01));
}

// V = OCV − I R and I V = P: with OCV 16.4116 V (4S full), R = 0.02 Ω and P = 130 W, the
// quadratic 0.02 I² − 16.4116 I + 130 = 0 has its smaller root I = 7.9992 A, V = 16.2516 V.
TEST(BatteryTest, LoadSolvesTheCircuit) {
  const Battery b(BatteryConfig{true, 4, 5.0, 0.005, 1.0, true});
  EXPECT_NEAR(b.resistance(), 0.02, 1e-15);
  EXPECT_NEAR(b.open_circuit_voltage(), 4 * 4.1029, 1e-12);
  const BatteryDraw d = b.draw(130.0);
  const double ocv = 4 * 4.1029;
  EXPECT_NEAR(d.current, (ocv - std::sqrt(ocv * ocv - 4 * 0.02 * 130)) / (2 * 0.02), 1e-9);
  EXPECT_NEAR(d.current, 7.9992, 1e-4);
  EXPECT_NEAR(d.voltage, 16.2516, 1e-4);
  EXPECT_NEAR(d.voltage * d.current, 130.0, 1e-9);
  EXPECT_NEAR(d.voltage, ocv - 0.02 * d.current, 1e-12);
  EXPECT_FALSE(d.limited);
  // Beyond the maximum power OCV²/4R the pack gives that and says so.
  const BatteryDraw over = b.draw(ocv * ocv / (4 * 0.02) * 1.5);
  EXPECT_TRUE(over.limited);
  EXPECT_NEAR(over.current, ocv / (2 * 0.02), 1e-9);
  EXPECT_NEAR(over.voltage, ocv / 2, 1e-9);
  // The thrust limit: (V / V_full)².
  EXPECT_NEAR(b.thrust_scale(ocv / 2), 0.25, 1e-12);
  EXPECT_DOUBLE_EQ(b.thrust_scale(2 * ocv), 1.0);
}

// The charge is all there is: the step that empties the pack draws only what is left, and an
// empty pack gives no voltage, so no power (it once went on delivering from nothing).
TEST(BatteryTest, AnEmptyPackGivesNothing) {
  Battery b(BatteryConfig{true, 4, 1e-6, 0.005, 1.0, true});  // 3.6e-3 C
  const BatteryDraw d = b.draw(200.0);
  ASSERT_GT(d.current * 1.0, 3.6e-3);  // a whole 1 s step would draw far more than it holds
  b.discharge(d, 1.0);
  EXPECT_EQ(b.soc(), 0.0);
  EXPECT_NEAR(b.energy_delivered(), d.voltage * 3.6e-3, 1e-12);
  EXPECT_EQ(b.open_circuit_voltage(), 0.0);
  const BatteryDraw empty = b.draw(200.0);
  EXPECT_EQ(empty.current, 0.0);
  EXPECT_EQ(empty.voltage, 0.0);
  EXPECT_TRUE(empty.limited);
  EXPECT_EQ(b.thrust_scale(empty.voltage), 0.0);
  const double before = b.energy_delivered();
  b.discharge(empty, 1.0);
  EXPECT_EQ(b.energy_delivered(), before);
}

// A constant-current discharge walks down the curve: after t seconds at I amperes the state of
// charge is s0 − I t / (3600 C), the terminal voltage OCV(s) − I R, the energy ∫ V I dt.
TEST(BatteryTest, ConstantCurrentDischargeFollowsTheCurve) {
  const BatteryConfig c{true, 1, 2.0, 0.01, 1.0, true};
  Battery b(c);
  const double current = 4.0;  // 2C: empty in 1800 s
  const double dt = 0.5;
  double energy = 0.0;
  for (int k = 1; k <= 3600; ++k) {
    const double soc = b.soc();
    BatteryDraw d{current, cell_open_circuit_voltage(soc) - current * 0.01, false};
    energy += d.voltage * current * dt;
    b.discharge(d, dt);
    const double expected = std::max(0.0, 1.0 - current * k * dt / (3600 * 2.0));
    ASSERT_NEAR(b.soc(), expected, 1e-12) << "at t = " << k * dt << " s";
    ASSERT_NEAR(b.open_circuit_voltage(), expected > 0.0 ? cell_open_circuit_voltage(expected) : 0.0, 1e-9);
  }
  EXPECT_DOUBLE_EQ(b.soc(), 0.0);
  EXPECT_NEAR(b.energy_delivered(), energy, 1e-6);
  // Over the whole discharge ∫ OCV dQ is 3600 C ∫₀¹ OCV(s) ds: the curve's mean times the charge.
  double mean = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) mean += cell_open_circuit_voltage((i + 0.5) / n) / n;
  const double delivered_ideal = 3600 * 2.0 * mean - current * current * 0.01 * 1800;
  EXPECT_NEAR(b.energy_delivered(), delivered_ideal, 2e-3 * delivered_ideal);
}

}  // namespace
}  // namespace octosim::sim
