#pragma once
/// Helpers of the learning tests: a calm hover config, an environment's setup, and one
/// vehicle stepped through a batch of one.

#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

#include "learning/vehicle_batch.hpp"

namespace octosim::learning::testing {

/// The hover preset in still air, starting at rest at height z [m], its target (0, 0, 1.5 m, 0)
/// from the start (a climb of 1 µs).
inline nlohmann::json calm_hover(double z) {
  return {{"scenario", "hover"},
          {"initial_state", {{"z", z}}},
          {"reference", {{"climb", 1e-6}}},
          {"disturbances", {{"wind", "none"}, {"gusts", nlohmann::json::array()}}}};
}

inline std::shared_ptr<const EnvSetup> setup(const nlohmann::json& config, const nlohmann::json& options) {
  return std::make_shared<const EnvSetup>(config, options);
}

/// One vehicle: reset with `seed`, then stepped with the same action each step.
struct One {
  One(std::shared_ptr<const EnvSetup> s, std::uint64_t seed) : batch(std::move(s), 1, 1) {
    batch.reset(&seed);
  }
  void step(const std::vector<double>& action) { batch.step(action.data()); }
  const double* obs() const { return batch.obs(); }
  double reward() const { return batch.reward()[0]; }
  bool terminated() const { return batch.terminated()[0]; }
  bool truncated() const { return batch.truncated()[0]; }
  const sim::PlantState& state() const { return batch.episode(0).state(); }
  VehicleBatch batch;
};

}  // namespace octosim::learning::testing
