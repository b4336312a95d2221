#pragma once
/// The environment's own options (README "The environment"): the action level, the observation's
/// source, the steps, the reward's weights, the terminations and the domain randomisation. Read
/// from one JSON object whose errors name the option by JSON Pointer ("/reward/position"), as a
/// run config's do.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "config/run_config_json.hpp"

namespace octosim::learning {

/// What an action is: eight rotor thrusts [N]; collective thrust [N] and φ, θ, ψ [rad] through the
/// adaptive controller's attitude loops; or an x, y, z [m], ψ [rad] setpoint flown by the whole
/// cascade of the config's controller.
enum class ActionLevel { thrusts, attitude, position };
/// Where the observed state comes from: the plant's truth, or what the controller flies on (the
/// sensors, and the estimator when the config runs one).
enum class ObservationSource { truth, estimated };

const char* to_string(ActionLevel a);
const char* to_string(ObservationSource o);

/// r = alive − position |p − p_ref|² − velocity |v − v_ref|² − attitude (φ² + θ²) − yaw e_ψ²
///     − rates (φ̇² + θ̇² + ψ̇²) − effort mean_j (F_j / F_max)² − change mean_j (ΔF_j / F_max)²
///     − terminated (once, on the step that terminates)
struct RewardWeights {
  double alive = 1.0;
  double position = 1.0;    // [1/m²]
  double velocity = 0.1;    // [s²/m²]
  double attitude = 0.1;    // [1/rad²]
  double yaw = 0.1;         // [1/rad²]
  double rates = 0.01;      // [s²/rad²]
  double effort = 0.0;      // per mean squared thrust fraction
  double change = 0.0;      // per mean squared change of the thrust fraction from the last step
  double terminated = 0.0;  // a penalty on the step that terminates
};

/// An episode terminates when tilt = arccos(cos φ cos θ) > max_tilt, |p − p_ref| > max_position_error,
/// when the plant touches the ground (z < 0 after a plant step) with `ground`, or when its state
/// is no longer finite; it is truncated after max_episode_steps steps.
struct Termination {
  double max_tilt = 1.0;            // [rad]
  double max_position_error = 5.0;  // [m]
  bool ground = true;
  long long max_episode_steps = 1000;
};

struct EnvOptions {
  ActionLevel action = ActionLevel::thrusts;
  ObservationSource observation = ObservationSource::truth;
  int control_steps = 10;  // control steps (dt_control each) per environment step
  RewardWeights reward;
  Termination termination;
  /// Sweep-spec draws, JSON Pointer → distribution (sweep_spec.hpp's `random.draws`).
  nlohmann::json randomize = nlohmann::json::object();
  std::uint64_t randomize_seed = 0;  // the sweep's `random.seed` the draws are made from
};

struct OptionsParse {
  EnvOptions options;
  std::vector<config::FieldError> errors;
  bool ok() const { return errors.empty(); }
};

/// Reads an options object; unknown fields, wrong types and out-of-range values are errors.
OptionsParse parse_env_options(const nlohmann::json& doc);
nlohmann::json to_json(const EnvOptions& o);

}  // namespace octosim::learning
