#include "control/fuzzy/triangular_mf.hpp"

#include <cmath>
#include <stdexcept>

namespace octosim::control {

TriangularMf::TriangularMf(double left, double peak, double right, Shoulder shoulder)
    : left_(left), peak_(peak), right_(right), shoulder_(shoulder) {
  const bool left_ok = shoulder == Shoulder::left || (std::isfinite(left) && left < peak);
  const bool right_ok = shoulder == Shoulder::right || (std::isfinite(right) && peak < right);
  if (!std::isfinite(peak) || !left_ok || !right_ok) {
    throw std::invalid_argument("TriangularMf: need left < peak < right, all finite");
  }
}

double TriangularMf::membership(double x) const {
  if (x <= peak_) {
    if (shoulder_ == Shoulder::left) return 1.0;
    return x <= left_ ? 0.0 : (x - left_) / (peak_ - left_);
  }
  if (shoulder_ == Shoulder::right) return 1.0;
  return x >= right_ ? 0.0 : (right_ - x) / (right_ - peak_);
}

}  // namespace octosim::control
