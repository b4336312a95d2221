#include "control/flight_stack.hpp"

#include <gtest/gtest.h>

#include <cmath>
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
  FlightStack stack(make_controller(ControllerConfig{}, kDt), c, kDt);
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
    FlightStack stack(make_controller(ControllerConfig{}, kDt), c, kDt);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("controller.stack.dterm_cutoff"), std::string::npos) << e.what();
  }
  c.dterm_cutoff = 0.0;
  c.yaw_cutoff = 500.0;
  EXPECT_THROW(FlightStack(make_controller(ControllerConfig{}, kDt), c, kDt), std::invalid_argument);
  ControllerConfig bad;
  bad.stack.enabled = true;
  bad.stack.boundary_scale[5] = 0.0;
  EXPECT_THROW(make_controller(bad, kDt), std::invalid_argument);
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
