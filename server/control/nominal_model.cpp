#include "control/nominal_model.hpp"

#include <algorithm>
#include <cmath>

namespace octosim::control {

namespace {
constexpr double kMinThrustFraction = 0.1;  // of m g, for g = u3/m of x and y
constexpr double kMinCosTilt = 0.5;
}  // namespace

NominalTerms nominal_terms(Axis axis, const Measurement& m, double u3, const Prior& prior) {
  const double dphi = m.rate(Axis::phi), dtheta = m.rate(Axis::theta), dpsi = m.rate(Axis::psi);
  switch (axis) {
    case Axis::x:
    case Axis::y:
      return {0.0, std::max(u3, kMinThrustFraction * prior.mass * prior.g) / prior.mass};  // b1, b2
    case Axis::z: {
      const double c = std::max(std::cos(m.pos(Axis::phi)) * std::cos(m.pos(Axis::theta)), kMinCosTilt);
      return {-prior.g, c / prior.mass};  // b3
    }
    case Axis::phi:
      return {(prior.Iy - prior.Iz) / prior.Ix * dtheta * dpsi, 1.0 / prior.Ix};  // a4, b4
    case Axis::theta:
      return {(prior.Iz - prior.Ix) / prior.Iy * dphi * dpsi, 1.0 / prior.Iy};  // a7, b5
    case Axis::psi:
      return {(prior.Ix - prior.Iy) / prior.Iz * dphi * dtheta, 1.0 / prior.Iz};  // a10, b6
  }
  return {};
}

}  // namespace octosim::control
