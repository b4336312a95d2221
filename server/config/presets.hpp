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

}  // namespace octosim::config
