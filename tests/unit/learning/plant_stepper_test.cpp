#include "learning/plant_stepper.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "config/run_config_json.hpp"
#include "learning_test_util.hpp"
#include "sim/disturbances.hpp"

namespace octosim::learning {
namespace {

using nlohmann::json;

// Wind from the start, a gust and a motor lag: every term of the plant's step at work.
json windy() {
  json c = testing::calm_hover(5.0);
  c["disturbances"] = {{"wind", "constant"},
                       {"wind_accel", {0.2, -0.1, 0.05}},
                       {"wind_start", 0.0},
                       {"torque", "paper"},
                       {"gusts", {{{"t", 0.02}, {"duration", 0.03}, {"accel", {1.0, 0.5, 0.0}}}}}};
  c["plant"] = {{"motor_tau", 0.02}};
  return c;
}

TEST(PlantStepper, StepsEachItemAsOctorotorPlantStepBitForBit) {
  const config::RunConfig c = *config::parse_run_config(windy()).config;
  const sim::OctorotorPlant plant(c.plant);
  const sim::Disturbances dist(c.disturbances, c.dt_plant, c.seed);
  constexpr int n = 11;  // more than a tile, not a multiple of one
  std::vector<sim::PlantState> batched(n), alone(n);
  std::vector<sim::Thrusts> thrust(n), lambda(n);
  for (int i = 0; i < n; ++i) {
    batched[i].setZero();
    batched[i][sim::kZ] = 5.0 + 0.1 * i;
    batched[i][sim::kPhi] = 0.01 * i;
    alone[i] = batched[i];
    for (int j = 0; j < sim::kRotors; ++j) {
      thrust[i][j] = 1.5 + 0.05 * ((i + j) % 7);
      lambda[i][j] = j == i % 8 ? 0.6 : 1.0;
    }
  }
  const double h = c.dt_plant;
  std::vector<PlantStepItem> items(n);
  for (int k = 0; k < 60; ++k) {
    const double t = k * h;
    for (int i = 0; i < n; ++i) {
      items[i] = {&plant, &c.plant, &dist, t, thrust[i], lambda[i], &batched[i]};
      alone[i] = plant.step(t, h, alone[i], thrust[i], lambda[i], c.plant, dist);
    }
    step_plants(h, items);
  }
  for (int i = 0; i < n; ++i)
    EXPECT_EQ(std::memcmp(batched[i].data(), alone[i].data(), sizeof(double) * sim::kStates), 0) << i;
}

TEST(PlantStepper, AnEpisodesPlantIsTheConfigsPlantSteppedByHand) {
  // Thrust actions at one control step per environment step: the episode's state after each is
  // OctorotorPlant::step from the config's initial state with the config's disturbances.
  const auto s = testing::setup(windy(), {{"control_steps", 1}});
  testing::One v(s, 1);
  const config::RunConfig c = s->episode_config(1);
  const sim::OctorotorPlant plant(c.plant);
  sim::Disturbances dist(c.disturbances, c.dt_plant, c.seed);
  sim::PlantState x = sim::PlantState::Zero();
  x[sim::kZ] = 5.0;
  for (int k = 0; k < 50; ++k) {
    sim::Thrusts f;
    for (int j = 0; j < sim::kRotors; ++j) f[j] = 1.8 + 0.02 * ((k + j) % 5);
    v.step(std::vector<double>(f.data(), f.data() + sim::kRotors));
    dist.advance_to(k * c.dt_plant);
    x = plant.step(k * c.dt_plant, c.dt_plant, x, f, sim::Thrusts::Ones(), c.plant, dist);
    ASSERT_EQ(std::memcmp(v.state().data(), x.data(), sizeof(double) * sim::kStates), 0) << "step " << k;
  }
}

}  // namespace
}  // namespace octosim::learning
