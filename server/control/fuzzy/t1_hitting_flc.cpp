#include "control/fuzzy/t1_hitting_flc.hpp"

#include <cmath>
#include <stdexcept>

namespace octosim::control {

namespace {
double checked_beta(double beta) {
  if (!(beta > 0.0) || !std::isfinite(beta)) {
    throw std::invalid_argument("T1HittingFlc: beta must be positive and finite");
  }
  return beta;
}
}  // namespace

T1HittingFlc::T1HittingFlc(double beta)
    : sets_{TriangularMf(0.0, -checked_beta(beta), 0.0, TriangularMf::Shoulder::left),
            TriangularMf(-beta, 0.0, beta), TriangularMf(0.0, beta, 0.0, TriangularMf::Shoulder::right)} {}

double T1HittingFlc::output(double s) const {
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < sets_.size(); ++i) {
    const double alpha = sets_[i].membership(s);  // firing of rule i, (10)
    num += alpha * kSingletons[i];
    den += alpha;
  }
  // The sets are a partition of unity, so den = 1 (up to rounding) for every finite s.
  return num / den;  // weighted average, (12)
}

}  // namespace octosim::control
