#include <gtest/gtest.h>

#include <cstring>

#include "learning_test_util.hpp"

namespace octosim::learning {
namespace {

using nlohmann::json;
using testing::calm_hover;
using testing::setup;

// Random starts, a drawn mass, noisy sensors and the estimator: everything a seed decides.
json rich_config() {
  json c = calm_hover(2.0);
  c["sensors"] = {{"model", "imu_gnss"}};
  c["estimator"] = {{"type", "ekf"}};
  return c;
}

json rich_options(const char* action) {
  return {{"action", action},
          {"observation", "estimated"},
          {"termination", {{"max_episode_steps", 7}}},
          {"randomize",
           {{"/plant/mass", {{"dist", "uniform"}, {"min", 1.4}, {"max", 1.8}}},
            {"/initial_state/x", {{"dist", "normal"}, {"mean", 0.0}, {"sd", 0.3}}}}}};
}

std::vector<double> action_for(const EnvSetup& s, int i, int k) {
  std::vector<double> a(static_cast<std::size_t>(s.action_size()));
  const auto lo = s.action_low(), hi = s.action_high();
  for (std::size_t j = 0; j < a.size(); ++j)  // a fixed, vehicle- and step-dependent pattern
    a[j] = lo[j] + (hi[j] - lo[j]) * (0.3 + 0.05 * ((i * 7 + k * 3 + static_cast<int>(j)) % 5));
  return a;
}

void expect_batch_is_its_vehicles(const char* action) {
  const auto s = setup(rich_config(), rich_options(action));
  constexpr int n = 5, steps = 20;  // 20 steps: every vehicle autoresets twice (7-step episodes)
  VehicleBatch batch(s, n, 2);
  std::vector<std::uint64_t> seeds;
  for (int i = 0; i < n; ++i) seeds.push_back(100 + static_cast<std::uint64_t>(i));
  batch.reset(seeds.data());
  std::vector<std::vector<double>> obs(n), rew(n);
  std::vector<std::vector<bool>> done(n);
  for (int k = 0; k < steps; ++k) {
    std::vector<double> actions;
    for (int i = 0; i < n; ++i) {
      const auto a = action_for(*s, i, k);
      actions.insert(actions.end(), a.begin(), a.end());
    }
    batch.step(actions.data());
    for (int i = 0; i < n; ++i) {
      obs[i].insert(obs[i].end(), batch.obs() + i * 16, batch.obs() + (i + 1) * 16);
      rew[i].push_back(batch.reward()[i]);
      done[i].push_back(batch.terminated()[i] || batch.truncated()[i]);
    }
  }
  for (int i = 0; i < n; ++i) {
    VehicleBatch one(s, 1, 1);
    one.reset(&seeds[static_cast<std::size_t>(i)]);
    for (int k = 0; k < steps; ++k) {
      one.step(action_for(*s, i, k).data());
      EXPECT_EQ(std::memcmp(one.obs(), obs[i].data() + k * 16, 16 * sizeof(double)), 0)
          << "vehicle " << i << " step " << k;
      EXPECT_EQ(one.reward()[0], rew[i][static_cast<std::size_t>(k)]) << "vehicle " << i << " step " << k;
      EXPECT_EQ(one.terminated()[0] || one.truncated()[0], done[i][static_cast<std::size_t>(k)]);
    }
  }
  // The autoresets happened: step 7 (index 6) ended an episode, step 8 began the next one.
  EXPECT_TRUE(done[0][6]);
  EXPECT_FALSE(done[0][7]);
}

TEST(VehicleBatch, IsBitForBitItsVehiclesFlownAloneAcrossAutoresets) {
  expect_batch_is_its_vehicles("thrusts");
  expect_batch_is_its_vehicles("attitude");
  expect_batch_is_its_vehicles("position");
}

TEST(VehicleBatch, AResetWithASeedIsReproducibleAndSeedsDiffer) {
  const auto s = setup(rich_config(), rich_options("thrusts"));
  VehicleBatch a(s, 1, 1), b(s, 1, 1);
  std::uint64_t seed = 42, other = 43;
  a.reset(&seed);
  b.reset(&other);
  EXPECT_NE(std::memcmp(a.obs(), b.obs(), 16 * sizeof(double)), 0);  // x drawn, sensors' noise
  const std::vector<double> obs0(a.obs(), a.obs() + 16);
  const std::vector<double> hover(8, 2.0);
  for (int k = 0; k < 5; ++k) a.step(hover.data());
  const std::vector<double> obs5(a.obs(), a.obs() + 16);
  a.reset(&seed);
  EXPECT_EQ(std::memcmp(a.obs(), obs0.data(), 16 * sizeof(double)), 0);
  for (int k = 0; k < 5; ++k) a.step(hover.data());
  EXPECT_EQ(std::memcmp(a.obs(), obs5.data(), 16 * sizeof(double)), 0);
  // reset_next moves to episode 1 of the same seed, a different draw.
  a.reset_next();
  EXPECT_NE(std::memcmp(a.obs(), obs0.data(), 16 * sizeof(double)), 0);
  EXPECT_EQ(a.current_seed(0), episode_seed(42, 1));
}

TEST(EnvSetup, BadOptionsAndConfigsNameTheirField) {
  auto options_error = [](const json& config, const json& options) {
    try {
      EnvSetup s(config, options);
    } catch (const SetupError& e) {
      return e.options.empty() ? std::string("config ") + e.config.at(0).message()
                               : e.options.at(0).message();
    }
    return std::string("accepted");
  };
  EXPECT_EQ(options_error(calm_hover(1), {{"reward", {{"position", -1}}}}),
            "/reward/position: must be in [0, 1000000000], got -1");
  EXPECT_EQ(options_error(calm_hover(1), {{"action", "rates"}}),
            "/action: must be one of thrusts, attitude, position, got \"rates\"");
  EXPECT_EQ(options_error(calm_hover(1), {{"control_steps", 0}}),
            "/control_steps: must be in [1, 100000], got 0");
  EXPECT_NE(options_error(calm_hover(1), {{"colour", 1}}).find("/colour: unknown option"), std::string::npos);
  EXPECT_EQ(options_error(calm_hover(1), {{"termination", {{"max_tilt", 4}}}}),
            "/termination/max_tilt: must be in [0, 3.141592653589793] rad, got 4 rad");
  json pid = calm_hover(1);
  pid["controller"] = {{"type", "pid"}};
  EXPECT_NE(options_error(pid, {{"action", "attitude"}}).find("/action: attitude flies"), std::string::npos);
  EXPECT_EQ(options_error({{"plant", {{"mass", -1}}}}, json::object()),
            "config /plant/mass: must be in (0, 1000] kg, got -1 kg");
  const std::string bad_draw =
      options_error(calm_hover(1), {{"randomize", {{"/plant/mass", {{"dist", "uniform"}, {"min", 2}}}}}});
  EXPECT_EQ(bad_draw.rfind("/randomize/~1plant~1mass", 0), 0u) << bad_draw;
  EXPECT_EQ(
      options_error(calm_hover(1),
                    {{"randomize", {{"/dt_plant", {{"dist", "choice"}, {"values", {0.001}}}}}}}),
      "/randomize/~1dt_plant: dt_plant cannot be drawn: every vehicle steps on one clock, and the seed is "
      "the episode's");
  json battery = calm_hover(1);
  battery["battery"] = {{"enabled", true}};
  EXPECT_EQ(options_error(battery, json::object()),
            "config /battery/enabled: the environment has no battery: must be false");
  json split = calm_hover(1);
  split["power"] = {{"split", "min_power"}};
  EXPECT_EQ(options_error(split, json::object()),
            "config /power/split: the environment splits no thrust for power: must be allocator");
  json prior = calm_hover(1);
  prior["plant"]["aero"] = {{"coaxial", {{"enabled", true}, {"allocator_prior", true}}}};
  EXPECT_EQ(
      options_error(prior, json::object()),
      "config /plant/aero/coaxial/allocator_prior: the environment's allocator has no air prior: must be "
      "false");
}

}  // namespace
}  // namespace octosim::learning
