#include "control/smc_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "unit/control/rigid_body_model.hpp"

namespace octosim::control {
namespace {

using testing::fly;
using testing::RigidBodyParams;

constexpr double kDt = 1e-3;

TEST(SmcControllerTest, FliesTheStepsOnTheNominalPlant) {
  ControllerConfig config;
  config.type = ControllerType::smc;
  auto c = make_smc_controller(config, kDt);
  EXPECT_FALSE(c->has_estimates());
  const testing::FlightResult r = fly(*c, 18.0, 2.0, RigidBodyParams{}, RigidBodyParams{}, 1e9);
  ASSERT_TRUE(r.finite);
  EXPECT_LT(r.max_position_error_late, 0.01);
  EXPECT_NEAR(r.final_state[10], 0.3, 1e-3);
}

TEST(SmcControllerTest, DefaultGainsRideThroughThePapersMassStep) {
  ControllerConfig config;
  config.type = ControllerType::smc;
  auto c = make_smc_controller(config, kDt);
  RigidBodyParams heavy;
  heavy.mass *= 1.5;
  heavy.Ix *= 1.75;
  heavy.Iy *= 1.75;
  heavy.Iz *= 1.75;
  const testing::FlightResult r = fly(*c, 30.0, 18.0, RigidBodyParams{}, heavy, 20.0, 22.0, 26.0);
  ASSERT_TRUE(r.finite);
  EXPECT_LT(r.max_position_error_late, 0.1);  // a boundary-layer offset, not a fall
}

/// Steps, in the last two seconds of a hover, at which the roll moment jumps by more than half
/// the switching amplitude k·Ix: the signature of chattering.
int roll_moment_jumps(Switching sw) {
  ControllerConfig config;
  config.type = ControllerType::smc;
  config.smc.switching = sw;
  const double amplitude = config.smc.axes[idx(Axis::phi)].k * config.prior.Ix;
  auto c = make_smc_controller(config, kDt);
  testing::RigidBodyModel plant(RigidBodyParams{});
  testing::RigidBodyModel::State s{};
  s[6] = 0.05;  // start slightly rolled
  int jumps = 0;
  double last = 0.0;
  for (int n = 0; n < 3000; ++n) {
    Measurement m;
    m.v = s;
    const ControlOutput out = c->compute(n * kDt, m, Reference{});
    if (n > 1000 && std::fabs(out.u[3] - last) > 0.5 * amplitude) ++jumps;
    last = out.u[3];
    plant.step(s, {out.u[2], out.u[3], out.u[4], out.u[5]}, {0, 0, 0}, kDt);
  }
  return jumps;
}

TEST(SmcControllerTest, SignSwitchingChattersAndSaturationDoesNot) {
  EXPECT_GT(roll_moment_jumps(Switching::sign), 200);
  EXPECT_EQ(roll_moment_jumps(Switching::sat), 0);
}

}  // namespace
}  // namespace octosim::control
