#include "control/flight_stack.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>

#include "control/boundary_layer.hpp"
#include "control/controller_factory.hpp"

namespace octosim::control {
namespace {

constexpr double kDt = 1e-3;

/// A measurement that wanders like a noisy flight: a slow sine plus white noise on every state.
Measurement noisy(int k, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Measurement m;
  for (std::size_t i = 0; i < m.v.size(); ++i)
    m.v[i] = 0.05 * std::sin(0.01 * k + static_cast<double>(i)) + (i % 2 ? 5e-3 : 2e-4) * n(rng);
  m.v[4] += 1.5;  // z near its hover height
  return m;
}

Reference hover() {
  Reference r;
  r.z.pos = 1.5;
  return r;
}

AllocationFeedback fed_back(const ControlOutput& o) {
  AllocationFeedback fb;
  for (int i = 0; i < 4; ++i) fb.achieved[i] = o.u[2 + i];
  return fb;
}

/// Steps both controllers on the same measurements and expects equal outputs, bit for bit.
void expect_identical(Controller& a, Controller& b, int steps) {
  std::mt19937_64 rng(3);
  for (int k = 0; k < steps; ++k) {
    const Measurement m = noisy(k, rng);
    const ControlOutput oa = a.compute(k * kDt, m, hover());
    const ControlOutput ob = b.compute(k * kDt, m, hover());
    for (std::size_t i = 0; i < 6; ++i) ASSERT_EQ(oa.u[i], ob.u[i]) << "step " << k << " u" << i + 1;
    for (std::size_t i = 0; i < kAxes; ++i) {
      ASSERT_EQ(oa.s[i], ob.s[i]) << "step " << k;
      ASSERT_EQ(oa.f_hat[i], ob.f_hat[i]) << "step " << k;
      ASSERT_EQ(oa.g_hat[i], ob.g_hat[i]) << "step " << k;
    }
    ASSERT_EQ(oa.phi_d, ob.phi_d);
    ASSERT_EQ(oa.theta_d, ob.theta_d);
    a.adapt(fed_back(oa));
    b.adapt(fed_back(ob));
  }
}

TEST(FlightStackTest, OffTheFactoryBuildsTheLawItself) {
  for (ControllerType t : {ControllerType::it2_adaptive, ControllerType::t1_adaptive, ControllerType::smc,
                           ControllerType::pid}) {
    ControllerConfig c;
    c.type = t;
    c.stack.gyro_cutoff = 30.0;  // set, but the stack is off: nothing of it applies
    c.stack.boundary_scale.fill(4.0);
    EXPECT_EQ(dynamic_cast<FlightStack*>(make_controller(c, kDt).get()), nullptr);
    ControllerConfig plain;
    plain.type = t;
    auto a = make_controller(c, kDt), b = make_controller(plain, kDt);
    expect_identical(*a, *b, 400);
  }
}

TEST(FlightStackTest, OnWithEveryOptionOffGivesTheLawsOutputsBitForBit) {
  for (ControllerType t : {ControllerType::it2_adaptive, ControllerType::t1_adaptive, ControllerType::smc,
                           ControllerType::pid}) {
    ControllerConfig law;
    law.type = t;
    ControllerConfig stacked = law;
    stacked.stack = {};
    stacked.stack.enabled = true;  // every filter 0 (off), boundary_scale 1
    stacked.stack.gyro_cutoff = stacked.stack.dterm_cutoff = stacked.stack.velocity_cutoff = 0.0;
    stacked.stack.yaw_cutoff = 0.0;
    stacked.stack.gyro_notch_freq = 0.0;
    stacked.stack.boundary_scale.fill(1.0);
    auto a = make_controller(stacked, kDt), b = make_controller(law, kDt);
    ASSERT_NE(dynamic_cast<FlightStack*>(a.get()), nullptr);
    expect_identical(*a, *b, 400);
  }
}

TEST(FlightStackTest, TheLawSeesTheFilteredRatesAndTheRawStates) {
  FlightStackConfig c;
  c.enabled = true;
  c.gyro_notch_freq = 120.0;
  c.gyro_notch_bandwidth = 40.0;
  c.gyro_cutoff = 60.0;
  c.dterm_cutoff = 25.0;
  c.velocity_cutoff = 15.0;
  FlightStack stack(make_controller(ControllerConfig{}, kDt), c, kDt, Prior{});
  Biquad notch = Biquad::notch(120.0, 40.0, 1e3), gyro = Biquad::lowpass(60.0, 1e3),
         dterm = Biquad::lowpass(25.0, 1e3), vel = Biquad::lowpass(15.0, 1e3);
  std::mt19937_64 rng(5);
  for (int k = 0; k < 300; ++k) {
    const Measurement m = noisy(k, rng);
    if (k == 0) {
      for (Biquad* f : {&notch, &gyro, &dterm}) f->reset(m.v[7]);
      vel.reset(m.v[1]);
    }
    stack.compute(k * kDt, m, hover());
    const Measurement& seen = stack.filtered();
    EXPECT_EQ(seen.v[7], dterm.apply(gyro.apply(notch.apply(m.v[7])))) << k;  // φ̇
    EXPECT_EQ(seen.v[1], vel.apply(m.v[1])) << k;                             // ẋ
    for (std::size_t i = 0; i < m.v.size(); i += 2) EXPECT_EQ(seen.v[i], m.v[i]) << k;
  }
}

TEST(FlightStackTest, RejectsAFilterAboveNyquistNamingTheField) {
  FlightStackConfig c;
  c.enabled = true;
  c.dterm_cutoff = 800.0;
  try {
    FlightStack stack(make_controller(ControllerConfig{}, kDt), c, kDt, Prior{});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("controller.stack.dterm_cutoff"), std::string::npos) << e.what();
  }
  c.dterm_cutoff = 0.0;
  c.yaw_cutoff = 500.0;
  EXPECT_THROW(FlightStack(make_controller(ControllerConfig{}, kDt), c, kDt, Prior{}), std::invalid_argument);
  ControllerConfig bad;
  bad.stack.enabled = true;
  bad.stack.boundary_scale[5] = 0.0;
  EXPECT_THROW(make_controller(bad, kDt), std::invalid_argument);
}

/// A law that only keeps what it was asked for.
class RecordingLaw final : public Controller {
 public:
  ControlOutput compute(double, const Measurement&, const Reference& r) override {
    seen = r;
    return {};
  }
  Reference seen;
};

struct ObserverRig {
  RecordingLaw* law = nullptr;
  std::unique_ptr<FlightStack> stack;
};

ObserverRig observer_rig(double cutoff, double limit = 4.9) {
  FlightStackConfig c;
  c.enabled = true;
  c.gyro_cutoff = c.velocity_cutoff = c.yaw_cutoff = 0.0;
  c.disturbance_cutoff = cutoff;
  c.disturbance_limit = limit;
  auto law = std::make_unique<RecordingLaw>();
  ObserverRig rig;
  rig.law = law.get();
  rig.stack = std::make_unique<FlightStack>(std::move(law), c, kDt, Prior{});
  return rig;
}

/// Flies the observer on a vehicle at a fixed attitude whose velocity changes by `accel` [m/s²]
/// each step while the allocator reports `thrust` [N]; returns the last reference the law saw.
Reference observe(FlightStack& stack, RecordingLaw& law, double phi, double theta, double psi,
                  const std::array<double, 3>& accel, double thrust, int steps) {
  Measurement m;
  m.v[6] = phi;
  m.v[8] = theta;
  m.v[10] = psi;
  m.v[4] = 1.5;
  AllocationFeedback fb;
  fb.achieved[0] = thrust;
  for (int k = 0; k < steps; ++k) {
    stack.compute(k * kDt, m, hover());
    stack.adapt(fb);
    for (int i = 0; i < 3; ++i) m.v[2 * i + 1] += accel[i] * kDt;
  }
  return law.seen;
}

// Level, a side wind of 0.3 m/s² and a vehicle 20 % heavier than the prior believes: the thrust
// that holds it, 1.2 m̂ g, leaves (0 + g) − 1.2 g = −0.2 g unexplained vertically.
TEST(FlightStackObserverTest, LevelWindAndAHeavierVehicleAreWhatTheThrustDoesNotExplain) {
  ObserverRig rig = observer_rig(2.0);
  const Prior p;
  const Reference r = observe(*rig.stack, *rig.law, 0.0, 0.0, 0.0, {0.3, 0.0, 0.0}, 1.2 * p.mass * p.g, 4000);
  EXPECT_NEAR(r.x.acc, -0.3, 1e-9);
  EXPECT_NEAR(r.y.acc, 0.0, 1e-9);
  EXPECT_NEAR(r.z.acc, 0.2 * p.g, 1e-9);
}

// Tilted and accelerating exactly along its thrust axis with a specific thrust (11 m/s²) the prior
// mass does not give: nothing horizontal is unexplained, whatever the mass; vertically the
// difference between 11 m/s² and T/m̂ along the axis is.
TEST(FlightStackObserverTest, TheHorizontalEstimateOwesNothingToThePriorMass) {
  const double phi = 0.1, theta = -0.15, psi = 0.7, spec = 11.0;
  const double cf = std::cos(phi), sf = std::sin(phi), ct = std::cos(theta), st = std::sin(theta);
  const double cp = std::cos(psi), sp = std::sin(psi);
  const std::array<double, 3> b3 = {cf * st * cp + sf * sp, cf * st * sp - sf * cp, cf * ct};
  const Prior p;
  const std::array<double, 3> a = {spec * b3[0], spec * b3[1], spec * b3[2] - p.g};
  ObserverRig rig = observer_rig(2.0);
  const double thrust = 9.0 * p.mass;
  const Reference r = observe(*rig.stack, *rig.law, phi, theta, psi, a, thrust, 4000);
  EXPECT_NEAR(r.x.acc, 0.0, 1e-9);
  EXPECT_NEAR(r.y.acc, 0.0, 1e-9);
  EXPECT_NEAR(r.z.acc, -(spec - thrust / p.mass) * b3[2], 1e-9);
}

// The estimate passes the low-pass: after one step of a constant input it is the biquad's first
// output, and it never leaves ±disturbance_limit.
TEST(FlightStackObserverTest, TheEstimateIsTheLowPassOfTheUnexplainedForceWithinItsLimit) {
  ObserverRig rig = observer_rig(2.0, 1.0);
  Biquad lp = Biquad::lowpass(2.0, 1.0 / kDt);
  Measurement m;
  m.v[4] = 1.5;
  AllocationFeedback fb;
  const Prior p;
  fb.achieved[0] = p.mass * p.g;  // level hover: only the wind is unexplained
  double expected = 0.0;
  for (int k = 0; k < 3000; ++k) {
    rig.stack->compute(k * kDt, m, hover());
    if (k >= 1) expected = std::clamp(lp.apply(2.5), -1.0, 1.0);  // from the second step on
    ASSERT_NEAR(rig.law->seen.x.acc, -expected, 1e-9) << k;
    rig.stack->adapt(fb);
    m.v[1] += 2.5 * kDt;
  }
  EXPECT_EQ(rig.law->seen.x.acc, -1.0);  // 2.5 m/s² of wind held at the 1 m/s² limit
}

TEST(FlightStackObserverTest, RejectsACutoffAboveNyquistNamingTheField) {
  try {
    observer_rig(600.0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("controller.stack.disturbance_cutoff"), std::string::npos)
        << e.what();
  }
}

TEST(FlightStackTest, BoundaryScaleWidensEveryHittingTermAndSmcSwitchesToSat) {
  ControllerConfig c;
  c.smc.switching = Switching::sign;
  c.stack.enabled = true;
  c.stack.boundary_scale = {1.0, 2.0, 3.0, 4.0, 5.0, 6.0};
  const ControllerConfig out = with_boundary_layer(c);
  for (std::size_t i = 0; i < kAxes; ++i) {
    EXPECT_EQ(out.adaptive.axes[i].beta, (i + 1.0) * c.adaptive.axes[i].beta);
    EXPECT_EQ(out.smc.axes[i].beta, (i + 1.0) * c.smc.axes[i].beta);
  }
  EXPECT_EQ(out.smc.switching, Switching::sat);
  c.stack.enabled = false;
  EXPECT_EQ(with_boundary_layer(c).smc.switching, Switching::sign);
  EXPECT_EQ(with_boundary_layer(c).adaptive.axes[3].beta, c.adaptive.axes[3].beta);
}

TEST(BoundaryLayerTest, LinearInsideSignOutsideContinuousAtTheEdges) {
  for (double phi : {0.01, 0.5, 3.0}) {
    for (double s = -phi; s <= phi; s += phi / 64.0) EXPECT_DOUBLE_EQ(boundary_layer(s, phi), s / phi);
    for (double s : {1.0001 * phi, 2.0 * phi, 1e6 * phi}) {
      EXPECT_EQ(boundary_layer(s, phi), 1.0);
      EXPECT_EQ(boundary_layer(-s, phi), -1.0);
    }
    EXPECT_EQ(boundary_layer(phi, phi), 1.0);
    EXPECT_EQ(boundary_layer(-phi, phi), -1.0);
    EXPECT_EQ(boundary_layer(0.0, phi), 0.0);
    // Continuity: a step of ε in s moves the output by at most ε / Φ, across the edges too.
    const double eps = 1e-9 * phi;
    for (double s : {phi, -phi, 0.0, 0.5 * phi})
      EXPECT_LE(std::abs(boundary_layer(s + eps, phi) - boundary_layer(s - eps, phi)),
                2.0 * eps / phi * (1 + 1e-9));
  }
}

}  // namespace
}  // namespace octosim::control
