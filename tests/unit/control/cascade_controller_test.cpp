#include "control/cascade_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace octosim::control {
namespace {

constexpr double kDt = 1e-3;
constexpr double kTol = 1e-12;

/// A law that records what the cascade gave it and returns a fixed control.
struct Log {
  SubsystemInput in;
  int computes = 0;
  double adapted_u = NAN;
  bool adapted_limited = false;
  int adapts = 0;
};

class RecordingLaw final : public SubsystemLaw {
 public:
  RecordingLaw(Log& log, double u) : log_(log), u_(u) {}
  SubsystemOutput compute(const SubsystemInput& in) override {
    log_.in = in;
    ++log_.computes;
    return {u_, 10.0 * u_, 20.0 * u_, 30.0 * u_};
  }
  void adapt(double u, bool limited) override {
    log_.adapted_u = u;
    log_.adapted_limited = limited;
    ++log_.adapts;
  }

 private:
  Log& log_;
  double u_;
};

class CascadeControllerTest : public ::testing::Test {
 protected:
  CascadeController make(std::array<double, kAxes> u, double tilt_max = 0.5) {
    CascadeController::Laws laws;
    for (std::size_t i = 0; i < kAxes; ++i) laws[i] = std::make_unique<RecordingLaw>(log_[i], u[i]);
    return CascadeController(std::move(laws), tilt_max, CommandFilterConfig{}, kDt);
  }
  const Log& log(Axis a) const { return log_[idx(a)]; }

  std::array<Log, kAxes> log_;
};

TEST_F(CascadeControllerTest, EachLawGetsItsTrackingErrors) {
  CascadeController c = make({0.01, -0.02, 17.0, 0.1, 0.2, 0.3});
  Measurement m;
  m.v = {1.0, 0.1, 2.0, 0.2, 3.0, 0.3, 0.01, 0.02, 0.03, 0.04, 0.5, 0.06};
  Reference r;
  r.x = {1.5, 0.5, 0.05};
  r.y = {1.0, -0.5, 0.06};
  r.z = {2.0, 1.0, 0.07};
  r.psi = {0.25, 0.01, 0.08};
  const ControlOutput out = c.compute(0.0, m, r);
  EXPECT_NEAR(log(Axis::x).in.e, -0.5, kTol);
  EXPECT_NEAR(log(Axis::x).in.e_dot, -0.4, kTol);
  EXPECT_NEAR(log(Axis::x).in.yd_ddot, 0.05, kTol);
  EXPECT_EQ(log(Axis::x).in.y, 1.0);  // the FLS inputs are the absolute state and rate
  EXPECT_EQ(log(Axis::x).in.y_dot, 0.1);
  EXPECT_NEAR(log(Axis::y).in.e, 1.0, kTol);
  EXPECT_NEAR(log(Axis::z).in.e, 1.0, kTol);
  EXPECT_NEAR(log(Axis::z).in.e_dot, -0.7, kTol);
  EXPECT_NEAR(log(Axis::psi).in.e, 0.25, kTol);
  EXPECT_NEAR(log(Axis::psi).in.e_dot, 0.05, kTol);
  // x and y are handed this step's thrust (their g is u3/m).
  EXPECT_EQ(log(Axis::x).in.u3, 17.0);
  EXPECT_EQ(log(Axis::y).in.u3, 17.0);
  EXPECT_EQ(log(Axis::phi).in.measurement, &m);
  // Estimates pass through per axis.
  EXPECT_EQ(out.s[idx(Axis::z)], 170.0);
  EXPECT_EQ(out.f_hat[idx(Axis::psi)], 6.0);
  EXPECT_EQ(out.g_hat[idx(Axis::theta)], 6.0);
  EXPECT_EQ((std::array<double, 4>{out.u[2], out.u[3], out.u[4], out.u[5]}),
            (std::array<double, 4>{17.0, 0.1, 0.2, 0.3}));
}

TEST_F(CascadeControllerTest, AttitudeReferenceIsTheFilteredInversionOfU1U2) {
  const double u1 = 0.1, u2 = -0.05;
  CascadeController c = make({u1, u2, 15.0, 0.0, 0.0, 0.0});
  Measurement m;
  m.v[10] = 0.4;  // ψ
  const TiltCommand expected = invert_tilt(u1, u2, 0.4, 0.5);
  CommandFilter phi_f(20.0, 0.9, kDt), theta_f(20.0, 0.9, kDt);
  ControlOutput out;
  for (int n = 0; n < 500; ++n) {
    out = c.compute(n * kDt, m, Reference{});
    phi_f.update(expected.phi_d);
    theta_f.update(expected.theta_d);
    ASSERT_NEAR(log(Axis::phi).in.e, -phi_f.value(), kTol);
    ASSERT_NEAR(log(Axis::phi).in.e_dot, -phi_f.rate(), kTol);
    ASSERT_NEAR(log(Axis::phi).in.yd_ddot, phi_f.accel(), kTol);
    ASSERT_NEAR(log(Axis::theta).in.e, -theta_f.value(), kTol);
    ASSERT_NEAR(log(Axis::theta).in.yd_ddot, theta_f.accel(), kTol);
  }
  EXPECT_NEAR(out.phi_d, expected.phi_d, 1e-3);  // settled
  EXPECT_NEAR(out.theta_d, expected.theta_d, 1e-3);
  EXPECT_EQ(out.u[0], u1);
  EXPECT_EQ(out.u[1], u2);
}

TEST_F(CascadeControllerTest, YawErrorTakesTheShortWayRound) {
  CascadeController c = make({0, 0, 15.0, 0, 0, 0});
  Measurement m;
  m.v[10] = std::numbers::pi - 0.01;
  Reference r;
  r.psi.pos = -std::numbers::pi + 0.01;
  c.compute(0.0, m, r);
  EXPECT_NEAR(log(Axis::psi).in.e, -0.02, 1e-12);
}

TEST_F(CascadeControllerTest, AdaptGetsTheAppliedControls) {
  CascadeController c = make({0.01, 0.02, 15.0, 0.1, 0.2, 0.3});
  c.compute(0.0, Measurement{}, Reference{});
  AllocationFeedback fb;
  fb.achieved = {14.0, 0.09, 0.18, 0.27};
  fb.limited[idx(Axis::psi)] = true;
  c.adapt(fb);
  EXPECT_EQ(log(Axis::z).adapted_u, 14.0);
  EXPECT_EQ(log(Axis::phi).adapted_u, 0.09);
  EXPECT_EQ(log(Axis::theta).adapted_u, 0.18);
  EXPECT_EQ(log(Axis::psi).adapted_u, 0.27);
  EXPECT_TRUE(log(Axis::psi).adapted_limited);
  EXPECT_FALSE(log(Axis::phi).adapted_limited);
  EXPECT_EQ(log(Axis::x).adapted_u, 0.01);
  EXPECT_FALSE(log(Axis::x).adapted_limited);
  for (const Log& l : log_) EXPECT_EQ(l.adapts, 1);
}

TEST_F(CascadeControllerTest, TiltClampLimitsXAndYWithTheClampedControl) {
  CascadeController c = make({0.9, 0.9, 15.0, 0, 0, 0}, 0.5);
  const ControlOutput out = c.compute(0.0, Measurement{}, Reference{});
  EXPECT_NEAR(std::hypot(out.u[0], out.u[1]), std::sin(0.5), kTol);
  c.adapt(AllocationFeedback{});
  EXPECT_TRUE(log(Axis::x).adapted_limited);
  EXPECT_TRUE(log(Axis::y).adapted_limited);
  EXPECT_EQ(log(Axis::x).adapted_u, out.u[0]);
  EXPECT_EQ(log(Axis::y).adapted_u, out.u[1]);
  EXPECT_FALSE(log(Axis::z).adapted_limited);
}

TEST_F(CascadeControllerTest, RejectsImpossibleParameters) {
  auto laws = [&] {
    CascadeController::Laws l;
    for (std::size_t i = 0; i < kAxes; ++i) l[i] = std::make_unique<RecordingLaw>(log_[i], 0.0);
    return l;
  };
  EXPECT_THROW(CascadeController(laws(), 0.0, CommandFilterConfig{}, kDt), std::invalid_argument);
  EXPECT_THROW(CascadeController(laws(), 1.6, CommandFilterConfig{}, kDt), std::invalid_argument);
  EXPECT_THROW(CascadeController(laws(), 0.5, CommandFilterConfig{0.0, 0.9}, kDt), std::invalid_argument);
  EXPECT_THROW(CascadeController(laws(), 0.5, CommandFilterConfig{}, 0.0), std::invalid_argument);
  CascadeController::Laws missing = laws();
  missing[3].reset();
  EXPECT_THROW(CascadeController(std::move(missing), 0.5, CommandFilterConfig{}, kDt), std::invalid_argument);
}

}  // namespace
}  // namespace octosim::control
