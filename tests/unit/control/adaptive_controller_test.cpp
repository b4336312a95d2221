#include "control/adaptive_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "unit/control/rigid_body_model.hpp"

namespace octosim::control {
namespace {

using testing::fly;
using testing::RigidBodyParams;

constexpr double kDt = 1e-3;

class AdaptiveControllerTest : public ::testing::Test {
 protected:
  static Measurement hover_at(double x, double y, double z) {
    Measurement m;
    m.v[0] = x;
    m.v[2] = y;
    m.v[4] = z;
    return m;
  }
  static Reference reference_at(double x, double y, double z) {
    Reference r;
    r.x.pos = x;
    r.y.pos = y;
    r.z.pos = z;
    return r;
  }
  /// The paper's parametric variation (§4): inertias 1.75×, mass 1.5×.
  static RigidBodyParams varied() {
    RigidBodyParams p;
    p.mass *= 1.5;
    p.Ix *= 1.75;
    p.Iy *= 1.75;
    p.Iz *= 1.75;
    return p;
  }
};

TEST_F(AdaptiveControllerTest, PriorsHoldHoverWithTheWeight) {
  ControllerConfig config;
  auto c = make_adaptive_controller(config, kDt);
  EXPECT_TRUE(c->has_estimates());
  const ControlOutput out = c->compute(0.0, hover_at(0.5, -0.5, 1.0), reference_at(0.5, -0.5, 1.0));
  // θ_F = −9.81, θ_g = 1/m for z: u3 = 9.81 / 0.625 = m g.
  EXPECT_NEAR(out.u[2], 1.6 * 9.81, 1e-9);
  EXPECT_NEAR(out.f_hat[idx(Axis::z)], -9.81, 1e-12);
  EXPECT_NEAR(out.g_hat[idx(Axis::z)], 1.0 / 1.6, 1e-12);
  EXPECT_NEAR(out.g_hat[idx(Axis::x)], 9.81, 1e-12);
  EXPECT_NEAR(out.g_hat[idx(Axis::phi)], 1.0 / 4.2e-2, 1e-9);
  EXPECT_NEAR(out.g_hat[idx(Axis::psi)], 1.0 / 7.5e-2, 1e-9);
  for (std::size_t i : {0u, 1u, 3u, 4u, 5u}) EXPECT_NEAR(out.u[i], 0.0, 1e-12) << i;
}

TEST_F(AdaptiveControllerTest, ThetaGInitAndColdStart) {
  ControllerConfig config;
  config.adaptive.axes[idx(Axis::z)].theta_g_init = 0.5;
  auto c = make_adaptive_controller(config, kDt);
  ControlOutput out = c->compute(0.0, hover_at(0, 0, 1), reference_at(0, 0, 1));
  EXPECT_NEAR(out.g_hat[idx(Axis::z)], 0.5, 1e-12);
  EXPECT_NEAR(out.u[2], 9.81 / 0.5, 1e-9);

  config.adaptive.cold_start = true;
  auto cold = make_adaptive_controller(config, kDt);
  out = cold->compute(0.0, hover_at(0, 0, 1), reference_at(0, 0, 1));
  for (std::size_t i = 0; i < kAxes; ++i) {
    EXPECT_NEAR(out.f_hat[i], 0.0, 1e-12) << i;
    EXPECT_NEAR(out.g_hat[i], config.adaptive.axes[i].theta_g_bounds[0], 1e-12) << i;
  }
}

TEST_F(AdaptiveControllerTest, EveryVariantFliesTheStepsThroughTheParameterChange) {
  struct Variant {
    const char* name;
    ControllerType type;
    Fou fou;
    TypeReduction tr;
  };
  for (const Variant& v :
       {Variant{"it2", ControllerType::it2_adaptive, Fou::scaled, TypeReduction::fast},
        Variant{"it2 km", ControllerType::it2_adaptive, Fou::scaled, TypeReduction::km},
        Variant{"t1", ControllerType::t1_adaptive, Fou::scaled, TypeReduction::fast},
        Variant{"sigma", ControllerType::it2_adaptive, Fou::uncertain_sigma, TypeReduction::fast},
        Variant{"mean", ControllerType::it2_adaptive, Fou::uncertain_mean, TypeReduction::fast}}) {
    ControllerConfig config;
    config.type = v.type;
    config.adaptive.fou = v.fou;
    config.adaptive.type_reduction = v.tr;
    auto c = make_adaptive_controller(config, kDt);
    // Mass and inertias jump at 20 s, wind blows from 22 s to 26 s; errors counted from 18 s.
    const testing::FlightResult r = fly(*c, 30.0, 18.0, RigidBodyParams{}, varied(), 20.0, 22.0, 26.0);
    ASSERT_TRUE(r.finite) << v.name;
    EXPECT_LT(r.max_position_error_late, 0.02) << v.name;
    EXPECT_LT(r.max_yaw_error_late, 1e-3) << v.name;
    EXPECT_NEAR(r.final_state[0], 1.0, 5e-3) << v.name;
    EXPECT_NEAR(r.final_state[2], 1.0, 5e-3) << v.name;
    EXPECT_NEAR(r.final_state[4], 1.0, 5e-3) << v.name;
    EXPECT_NEAR(r.final_state[10], 0.3, 1e-3) << v.name;
  }
}

TEST_F(AdaptiveControllerTest, TracksTightlyOnTheNominalPlant) {
  auto c = make_adaptive_controller(ControllerConfig{}, kDt);
  const testing::FlightResult r = fly(*c, 18.0, 2.0, RigidBodyParams{}, RigidBodyParams{}, 1e9);
  EXPECT_LT(r.max_position_error_late, 4e-3);
}

TEST_F(AdaptiveControllerTest, AdaptationRemovesTheOffsetTheHittingTermLeaves) {
  // 10 s after the mass step, no wind. With γ = 0 the hitting term alone holds z with the
  // boundary-layer offset β·(0.5 g/η)/c ≈ 19 mm; the adaptive laws take it away.
  auto final_altitude_error = [&](bool adapt) {
    ControllerConfig config;
    if (!adapt) {
      for (auto& a : config.adaptive.axes) a.gamma = {0, 0, 0, 0};
    }
    auto c = make_adaptive_controller(config, kDt);
    return std::fabs(fly(*c, 30.0, 18.0, RigidBodyParams{}, varied(), 20.0).final_state[4] - 1.0);
  };
  EXPECT_GT(final_altitude_error(false), 0.015);
  EXPECT_LT(final_altitude_error(true), 1e-3);
}

TEST_F(AdaptiveControllerTest, RejectsOtherTypes) {
  ControllerConfig config;
  config.type = ControllerType::smc;
  EXPECT_THROW(make_adaptive_controller(config, kDt), std::invalid_argument);
  config.type = ControllerType::it2_adaptive;
  config.adaptive.axes[2].theta_g_init = 100.0;  // outside [0.2, 2]
  EXPECT_THROW(make_adaptive_controller(config, kDt), std::invalid_argument);
}

}  // namespace
}  // namespace octosim::control
