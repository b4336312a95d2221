#pragma once
/// The boundary layer that replaces a sliding-mode law's hard switch (docs/model.md §11):
///   sat(s/Φ) = s/Φ for |s| ≤ Φ, sign(s) outside.
/// Inside the layer the hitting term is a proportional gain η/Φ on s, so a noisy s gives a noisy
/// but bounded command instead of ±η switched every step; outside it is the switch it replaces.

#include <algorithm>

namespace octosim::control {

/// @pre phi > 0 (the callers validate it).
inline double boundary_layer(double s, double phi) {
  return std::clamp(s / phi, -1.0, 1.0);
}

}  // namespace octosim::control
