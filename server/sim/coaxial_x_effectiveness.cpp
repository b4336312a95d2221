#include "sim/coaxial_x_effectiveness.hpp"

#include <cmath>

namespace octosim::sim {

std::array<RotorGeometry, kRotors> coaxial_x_geometry(double arm) {
  const double k = std::sqrt(2.0) / 2.0 * arm;
  return {{{k, -k, +1},
           {k, -k, -1},  // arm 1 front-right
           {-k, -k, -1},
           {-k, -k, +1},  // arm 2 rear-right
           {-k, k, +1},
           {-k, k, -1},  // arm 3 rear-left
           {k, k, -1},
           {k, k, +1}}};  // arm 4 front-left
}

Effectiveness coaxial_x_effectiveness(double arm, double kappa) {
  const double k = std::sqrt(2.0) / 2.0 * arm;
  Effectiveness a;
  // (49)
  a << 1, 1, 1, 1, 1, 1, 1, 1,                                     // u3
      -k, -k, -k, -k, k, k, k, k,                                  // u4
      -k, -k, k, k, k, k, -k, -k,                                  // u5
      -kappa, kappa, kappa, -kappa, -kappa, kappa, kappa, -kappa;  // u6
  return a;
}

double residual_rotor_speed(const Thrusts& applied, double lift) {
  static constexpr double kSign[kRotors] = {-1, +1, +1, -1, -1, +1, +1, -1};
  double sum = 0.0;
  for (int j = 0; j < kRotors; ++j) sum += kSign[j] * std::sqrt(std::max(applied[j], 0.0) / lift);
  return sum;
}

}  // namespace octosim::sim
