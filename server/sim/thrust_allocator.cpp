#include "sim/thrust_allocator.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "sim/allocation_lexicographic.hpp"

namespace octosim::sim {

namespace {
constexpr double kPartnerWeight = 0.2;  // cost of the partner of a lost rotor, relative to 1
constexpr double kFeasibilityTol = 1e-12;
constexpr double kAchievedTol = 1e-9;  // relative: below it, the demand counts as met
}  // namespace

ThrustAllocator::ThrustAllocator(const Effectiveness& a, double thrust_max)
    : a_nominal_(a), a_(a), thrust_max_(thrust_max) {
  refresh();
}

void ThrustAllocator::set_known_effectiveness(int rotor_index, double lambda) {
  lambda_[rotor_index] = lambda;
  refresh();
}

void ThrustAllocator::set_effectiveness_prior(const Thrusts& prior) {
  prior_ = prior;
  refresh();
}

void ThrustAllocator::refresh() {
  a_ = a_nominal_ * prior_.cwiseProduct(lambda_).asDiagonal();
  // Cost weights of the weighted minimum norm: the coaxial partner of a faulty rotor sits at the
  // same point, so it can replace its thrust and moments without disturbing the other arms;
  // making it cheap (down to kPartnerWeight for a lost rotor) steers the lost share onto it.
  weight_.setOnes();
  for (int j = 0; j < kRotors; ++j) {
    const int partner = j ^ 1;  // rotors 1-2, 3-4, 5-6, 7-8 share an arm
    if (lambda_[j] < 1.0)
      weight_[partner] = std::min(weight_[partner], kPartnerWeight + (1.0 - kPartnerWeight) * lambda_[j]);
  }
  const Thrusts inv_w = weight_.cwiseInverse();
  const Eigen::Matrix4d aat = a_ * inv_w.asDiagonal() * a_.transpose();
  pinv_ = inv_w.asDiagonal() * a_.transpose() * aat.ldlt().solve(Eigen::Matrix4d::Identity());
  // The stages' rows in weighted coordinates, each normalised so that a stage's rows (roll and
  // pitch) weigh alike in its error.
  sqrt_weight_ = weight_.cwiseSqrt();
  for (int i = 0; i < 4; ++i) row_scale_[i] = 1.0 / std::max(a_.row(i).norm(), 1e-300);
  a_stages_ = row_scale_.asDiagonal() * a_ * sqrt_weight_.cwiseInverse().asDiagonal();
}

AllocationResult ThrustAllocator::allocate(const Vec4& u) const {
  AllocationResult out;
  Thrusts lo = Thrusts::Zero();
  Thrusts hi = Thrusts::Constant(thrust_max_);
  for (int j = 0; j < kRotors; ++j)
    if (lambda_[j] <= 0.0) hi[j] = 0.0;  // a rotor known to be lost is not asked for thrust

  Thrusts f = pinv_ * u;
  bool inside = true;
  for (int j = 0; j < kRotors; ++j)
    inside = inside && f[j] >= lo[j] - kFeasibilityTol && f[j] <= hi[j] + kFeasibilityTol;

  if (!inside) {
    // The clamped minimum-norm solution starts the stages (it is within the box); in weighted
    // coordinates x = √w·F the allocator's weighted norm is the plain one.
    std::array<int, kRotors> state{};  // 0 free, -1 at lower bound, +1 at upper bound
    Thrusts x, lo_w, hi_w;
    for (int j = 0; j < kRotors; ++j) {
      if (hi[j] <= lo[j] || f[j] <= lo[j]) {
        f[j] = lo[j];
        state[j] = -1;
      } else if (f[j] >= hi[j]) {
        f[j] = hi[j];
        state[j] = +1;
      }
      x[j] = f[j] * sqrt_weight_[j];
      lo_w[j] = lo[j] * sqrt_weight_[j];
      hi_w[j] = hi[j] * sqrt_weight_[j];
    }
    solve_lexicographic(a_stages_, row_scale_.cwiseProduct(u), lo_w, hi_w, x, state);
    f = x.cwiseQuotient(sqrt_weight_).cwiseMax(lo).cwiseMin(hi);
  }

  out.thrust = f;
  out.achieved = a_ * f;
  if (!inside)
    for (int j = 0; j < kRotors; ++j)
      out.saturated = out.saturated || (hi[j] > lo[j] && (f[j] <= lo[j] + 1e-9 || f[j] >= hi[j] - 1e-9));
  for (int i = 0; i < 4; ++i)
    out.limited[i] = std::abs(out.achieved[i] - u[i]) > kAchievedTol * std::max(1.0, std::abs(u[i]));
  return out;
}

}  // namespace octosim::sim
