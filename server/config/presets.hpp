#pragma once
/// The scenario presets: each a complete RunConfig built from the struct defaults.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "config/run_config.hpp"

namespace octosim::config {

struct PresetInfo {
  const char* name;
  const char* description;
};

const std::vector<PresetInfo>& preset_list();
std::optional<RunConfig> preset(std::string_view name);

/// The flight-stack profile tuned on `paper` for flying on the EKF of an imu_* suite with the
/// thrust applied as commanded (docs/model.md §11): the stack on, the velocity low-pass at 18 Hz,
/// the yaw low-pass at 5.5 Hz, roll and pitch boundary layers of 4 × β, a softer yaw surface (c 2),
/// the disturbance observer at 2 Hz, and the output predictor letting the EKF's corrections
/// through with τ 0.75 s (position), 0.3 s (velocity) and 0.5 s (attitude). On imu_gnss the law's x
/// and y surfaces are slower (c 6), the observer too (1.5 Hz), and the position corrections quicker
/// (τ 0.3 s). The realistic presets build on it; its figures are in the README's estimation table.
void estimated_flight_stack(RunConfig& c);

}  // namespace octosim::config
