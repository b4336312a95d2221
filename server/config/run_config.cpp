#include "config/run_config.hpp"

#include <cmath>

namespace octosim::config {

int RunConfig::plant_steps_per_control() const {
  return static_cast<int>(std::llround(dt_control / dt_plant));
}

long long RunConfig::control_steps() const {
  return std::llround(duration / dt_control);
}

}  // namespace octosim::config
