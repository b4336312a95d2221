#pragma once
/// What every vehicle of an environment shares: the run config (parsed once, by the run config's
/// own parser), the environment's options, and the domain randomisation, which is a sweep: episode
/// seed s is case s mod 10^15 of the sweep {"base": config, "random": {"seed": randomize_seed,
/// "draws": randomize}}, so its draws are the sweep's counter-based draws of that case, the
/// same on any thread and in any order.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <vector>

#include "config/run_config.hpp"
#include "learning/env_options.hpp"
#include "sweep/sweep_plan.hpp"

namespace octosim::learning {

/// A config or options refused: every error, with pointers into the run config (`config`) or
/// into the options (`options`).
struct SetupError : std::runtime_error {
  SetupError(std::vector<config::FieldError> config_errors, std::vector<config::FieldError> option_errors);
  std::vector<config::FieldError> config, options;
};

class EnvSetup {
 public:
  /// @throws SetupError.
  EnvSetup(const nlohmann::json& config_doc, const nlohmann::json& options_doc);

  const EnvOptions& options() const { return options_; }
  /// The base config (no draws), for what every episode has in common: dt, thrust_max.
  const config::RunConfig& base() const { return base_; }
  /// Episode `seed`'s config: the base with the draws of its sweep case, and `seed` as its seed
  /// (the sensors' noise, the turbulence). Parses only when there are draws.
  /// @throws SetupError when a draw leaves a config the parser refuses.
  config::RunConfig episode_config(std::uint64_t seed) const;

  /// The observation's size: the 12 rigid-body states, then the 4 errors to the target.
  static constexpr int kObservation = 16;
  int action_size() const;
  /// Each action element's bounds, the action space's low and high: an action is clipped to
  /// them (NaN to low) before it flies, thrusts then to the episode's own thrust_max.
  const std::vector<double>& action_low() const { return low_; }
  const std::vector<double>& action_high() const { return high_; }

 private:
  EnvOptions options_;
  config::RunConfig base_;
  std::optional<sweep::SweepPlan> draws_;
  std::vector<double> low_, high_;
};

/// The seed of episode k after a reset with `seed` (k = 0: `seed` itself), as every vehicle of a
/// vector environment and a single one autoreset.
std::uint64_t episode_seed(std::uint64_t seed, std::uint64_t k);

}  // namespace octosim::learning
