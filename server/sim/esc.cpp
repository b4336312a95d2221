#include "sim/esc.hpp"

#include <cmath>

namespace octosim::sim {

const Thrusts& Esc::update(double t, const Thrusts& commanded) {
  if (!holds()) {
    held_ = commanded;
    return held_;
  }
  // The tick count reached by t; the tolerance keeps k / rate computed as a sum of plant steps
  // (0.0025 s as five 0.0005 s steps, a little short) on its tick.
  const long long k = static_cast<long long>(std::floor(t * rate_ + 1e-9));
  if (k != tick_) {
    tick_ = k;
    held_ = commanded;
  }
  return held_;
}

}  // namespace octosim::sim
