#include "sim/thrust_allocator.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace octosim::sim {

namespace {
constexpr double kPriorityWeight = 1e3;   // thrust, roll, pitch against yaw (rows normalised)
constexpr double kRegularisation = 1e-6;  // picks small thrusts among equal fits
constexpr int kMaxActiveSetIterations = 64;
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

void ThrustAllocator::refresh() {
  a_ = a_nominal_ * lambda_.asDiagonal();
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
    // Rows scaled to unit norm first, so that the weights alone set the priority.
    Vec4 w(kPriorityWeight, kPriorityWeight, kPriorityWeight, 1.0);
    for (int i = 0; i < 4; ++i) w[i] /= std::max(a_.row(i).norm(), 1e-300);
    const Effectiveness wa = w.asDiagonal() * a_;
    const Eigen::Matrix<double, kRotors, kRotors> h =
        wa.transpose() * wa + Eigen::Matrix<double, kRotors, kRotors>(kRegularisation * weight_.asDiagonal());
    const Thrusts grad0 = -(wa.transpose() * (w.asDiagonal() * u));  // g of ½FᵀHF + gᵀF

    // Primal active set, started from the clamped minimum-norm solution (feasible).
    std::array<int, kRotors> state{};  // 0 free, -1 at lower bound, +1 at upper bound
    for (int j = 0; j < kRotors; ++j) {
      if (hi[j] <= lo[j]) {
        f[j] = lo[j];
        state[j] = -1;
      } else if (f[j] <= lo[j]) {
        f[j] = lo[j];
        state[j] = -1;
      } else if (f[j] >= hi[j]) {
        f[j] = hi[j];
        state[j] = +1;
      }
    }
    for (int iter = 0; iter < kMaxActiveSetIterations; ++iter) {
      Eigen::Matrix<double, kRotors, kRotors> m = h;
      Thrusts r = -grad0;
      for (int j = 0; j < kRotors; ++j) {
        if (state[j] == 0) continue;
        const double b = state[j] < 0 ? lo[j] : hi[j];
        r -= h.col(j) * b;
        m.row(j).setZero();
        m.col(j).setZero();
        m(j, j) = 1.0;
      }
      for (int j = 0; j < kRotors; ++j)
        if (state[j] != 0) r[j] = state[j] < 0 ? lo[j] : hi[j];
      const Thrusts target = m.ldlt().solve(r);

      double alpha = 1.0;
      int blocking = -1;
      for (int j = 0; j < kRotors; ++j) {
        if (state[j] != 0) continue;
        const double step = target[j] - f[j];
        if (target[j] < lo[j] - kFeasibilityTol && step < 0) {
          const double a = (lo[j] - f[j]) / step;
          if (a < alpha) alpha = a, blocking = j;
        } else if (target[j] > hi[j] + kFeasibilityTol && step > 0) {
          const double a = (hi[j] - f[j]) / step;
          if (a < alpha) alpha = a, blocking = j;
        }
      }
      if (blocking >= 0) {
        f += std::max(alpha, 0.0) * (target - f);
        const bool to_lower = target[blocking] < lo[blocking];
        f[blocking] = to_lower ? lo[blocking] : hi[blocking];
        state[blocking] = to_lower ? -1 : +1;
        continue;
      }
      f = target;
      // KKT: a variable held at a bound must have its gradient pushing against that bound.
      const Thrusts grad = h * f + grad0;
      int release = -1;
      double worst = 1e-8;  // well above rounding in the gradient (~1e-9), below the regularisation
      for (int j = 0; j < kRotors; ++j) {
        if (state[j] == 0 || hi[j] <= lo[j]) continue;
        const double violation = state[j] < 0 ? -grad[j] : grad[j];
        if (violation > worst) worst = violation, release = j;
      }
      if (release < 0) break;
      state[release] = 0;
    }
    f = f.cwiseMax(lo).cwiseMin(hi);
    polish(u, state, lo, hi, f);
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

void ThrustAllocator::polish(const Vec4& u, const std::array<int, kRotors>& state, const Thrusts& lo,
                             const Thrusts& hi, Thrusts& f) const {
  // The QP's regularisation biases a demand the rotors can meet by a hair; with its active set
  // fixed, the minimum-norm exact solution on the free rotors removes that bias when it exists.
  Effectiveness a_free = a_;
  Thrusts fixed = Thrusts::Zero();
  int n_free = 0;
  for (int j = 0; j < kRotors; ++j) {
    if (state[j] == 0) {
      ++n_free;
    } else {
      a_free.col(j).setZero();
      fixed[j] = f[j];
    }
  }
  if (n_free < 4) return;
  const Thrusts inv_w = weight_.cwiseInverse();
  const Eigen::Matrix4d m = a_free * inv_w.asDiagonal() * a_free.transpose();
  Eigen::LDLT<Eigen::Matrix4d> ldlt(m);
  if (ldlt.info() != Eigen::Success || ldlt.vectorD().minCoeff() <= 1e-12 * ldlt.vectorD().maxCoeff()) return;
  const Thrusts exact = fixed + inv_w.asDiagonal() * a_free.transpose() * ldlt.solve(u - a_ * fixed);
  for (int j = 0; j < kRotors; ++j)
    if (exact[j] < lo[j] - kFeasibilityTol || exact[j] > hi[j] + kFeasibilityTol) return;
  if (((a_ * exact) - u).norm() > kAchievedTol * std::max(1.0, u.norm())) return;
  f = exact.cwiseMax(lo).cwiseMin(hi);
}

}  // namespace octosim::sim
