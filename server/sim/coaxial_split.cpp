#include "sim/coaxial_split.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <cmath>

namespace octosim::sim {

namespace {

constexpr int kMaxIterations = 40;
constexpr double kTolerance = 1e-11;  // on the row-normalised residual |A F − w| [N]

struct Dual {
  const Eigen::Matrix<double, 4, kRotors>& a;  // rows normalised
  const Vec4& w;
  const Thrusts& kappa;
  const Thrusts& hi;

  // F(y) and the dual value D(y) = Σ_j (κ_j F_j^{3/2} − z_j F_j) + yᵀw (concave; to be maximised).
  double eval(const Vec4& y, Thrusts& f) const {
    double d = y.dot(w);
    for (int j = 0; j < kRotors; ++j) {
      const double z = a.col(j).dot(y);
      double fj = 0.0;
      if (z > 0.0 && hi[j] > 0.0) {
        const double r = z / (1.5 * kappa[j]);
        fj = std::min(r * r, hi[j]);
      }
      f[j] = fj;
      d += kappa[j] * fj * std::sqrt(fj) - z * fj;
    }
    return d;
  }
};

}  // namespace

double split_cost(const Thrusts& f, const Thrusts& kappa) {
  const auto p = f.cwiseMax(0.0).array();
  return (kappa.array() * p * p.sqrt()).sum();
}

SplitResult min_power_split(const Effectiveness& a_in, const Thrusts& allocated, const Thrusts& kappa,
                            double thrust_max) {
  SplitResult out;
  out.thrust = allocated;
  // Rows to unit norm: one tolerance for thrust [N] and moments [N m] alike.
  Eigen::Matrix<double, 4, kRotors> a = a_in;
  for (int i = 0; i < 4; ++i) {
    const double n = a.row(i).norm();
    if (n == 0.0) return out;
    a.row(i) /= n;
  }
  Thrusts hi;
  for (int j = 0; j < kRotors; ++j) hi[j] = a.col(j).squaredNorm() > 0.0 ? thrust_max : 0.0;
  const Vec4 w = a * allocated;
  const Dual dual{a, w, kappa, hi};

  // Start from the y whose stationarity the allocator's answer satisfies best (least squares).
  Thrusts z0;
  for (int j = 0; j < kRotors; ++j) z0[j] = 1.5 * kappa[j] * std::sqrt(std::max(allocated[j], 0.0));
  const Eigen::Matrix4d aat = a * a.transpose();
  Vec4 y = aat.ldlt().solve(a * z0);
  Thrusts f;
  double d = dual.eval(y, f);
  for (int it = 0; it < kMaxIterations; ++it) {
    const Vec4 g = w - a * f;  // the dual's gradient: what F(y) misses
    if (g.cwiseAbs().maxCoeff() < kTolerance) {
      out.converged = true;
      out.iterations = it;
      break;
    }
    Eigen::Matrix4d h = Eigen::Matrix4d::Zero();  // −(the dual's Hessian)
    for (int j = 0; j < kRotors; ++j) {
      if (f[j] <= 0.0 || f[j] >= hi[j]) continue;  // at a limit: F_j does not move with y
      const double dfdz = 2.0 * std::sqrt(f[j]) / (1.5 * kappa[j]);
      h.noalias() += dfdz * a.col(j) * a.col(j).transpose();
    }
    h.diagonal().array() += 1e-12 * (1.0 + h.diagonal().maxCoeff());
    const Vec4 step = h.ldlt().solve(g);
    double s = 1.0;
    Thrusts f_try;
    double d_try = dual.eval(y + step, f_try);
    // Near the answer the dual's gain is below its rounding: the full Newton step is taken when
    // it shrinks what F(y) misses. Elsewhere, backtracking (Armijo) on the concave dual.
    if ((w - a * f_try).norm() < 0.5 * g.norm()) {
      y += step;
      f = f_try;
      d = d_try;
      out.iterations = it + 1;
      continue;
    }
    while (d_try < d + 1e-4 * s * g.dot(step) && s > 1e-10) {
      s *= 0.5;
      d_try = dual.eval(y + s * step, f_try);
    }
    if (d_try < d) break;  // no ascent left: stalled short of the tolerance
    y += s * step;
    f = f_try;
    d = d_try;
    out.iterations = it + 1;
  }
  if (!out.converged) {
    const Vec4 g = w - a * f;
    out.converged = g.cwiseAbs().maxCoeff() < kTolerance;
  }
  if (!out.converged || split_cost(f, kappa) > split_cost(allocated, kappa)) {
    out.converged = false;
    return out;
  }
  out.thrust = f;
  return out;
}

Thrusts coaxial_kappa(const Thrusts& t, const CoaxialPairParams& p) {
  Thrusts k;
  for (int j = 0; j < kRotors; j += 2) {
    const PairThrust f = induced_power_factors({t[j], t[j + 1]}, p);
    k[j] = f.upper;
    k[j + 1] = f.lower;
  }
  return k;
}

Thrusts coaxial_thrusts(const Thrusts& command, const CoaxialPairParams& p) {
  Thrusts t = command;
  for (int j = 0; j < kRotors; j += 2) {
    const PairFactors f = pair_factors({command[j], command[j + 1]}, p);
    t[j] *= f.thrust.upper;
    t[j + 1] *= f.thrust.lower;
  }
  return t;
}

Vec4 coaxial_wrench(const Effectiveness& a, const Thrusts& command, const CoaxialPairParams& p) {
  Vec4 u = a * coaxial_thrusts(command, p);
  u[3] = a.row(3).dot(command);
  return u;
}

namespace {

// A value with its first and second derivatives in one variable: φ, ψ and their derivatives in
// σ exactly, without writing them out by hand.
struct Jet {
  double v, d, dd;
};
Jet operator+(Jet a, Jet b) {
  return {a.v + b.v, a.d + b.d, a.dd + b.dd};
}
Jet operator-(Jet a, Jet b) {
  return {a.v - b.v, a.d - b.d, a.dd - b.dd};
}
Jet operator*(Jet a, Jet b) {
  return {a.v * b.v, a.d * b.v + a.v * b.d, a.dd * b.v + 2.0 * a.d * b.d + a.v * b.dd};
}
Jet operator*(double s, Jet a) {
  return {s * a.v, s * a.d, s * a.dd};
}
Jet operator+(double s, Jet a) {
  return {s + a.v, a.d, a.dd};
}
// g(a) for g's value and derivatives at a.v.
Jet chain(Jet a, double g, double g1, double g2) {
  return {g, g1 * a.d, g2 * a.d * a.d + g1 * a.dd};
}
Jet sqrt(Jet a) {
  const double s = std::sqrt(a.v);
  return chain(a, s, 0.5 / s, -0.25 / (s * a.v));
}
Jet inverse(Jet a) {
  const double r = 1.0 / a.v;
  return chain(a, r, -r * r, 2.0 * r * r * r);
}
Jet two_thirds_power(Jet a) {
  const double g = std::cbrt(a.v * a.v);
  return chain(a, g, (2.0 / 3.0) * g / a.v, (-2.0 / 9.0) * g / (a.v * a.v));
}

// One pair carrying thrust 1 with the share σ on the lower rotor (sim/coaxial_pair.cpp's inflows
// at T_u = 1 − σ, T_l = σ, q = 1; the coplanar inflow is then 1): each rotor's induced power
// T_j w_j, which under the closure is its command to the power 3/2.
struct PairAtShare {
  Jet upper, lower;
};
PairAtShare pair_at_share(double sigma, double c) {
  const Jet tu{1.0 - sigma, -1.0, 0.0}, tl{sigma, 1.0, 0.0};
  const Jet vu = sqrt(tu), b = tu * vu;
  const Jet wake = 2.0 * inverse(b + sqrt(b * b + 4.0 * tl));
  return {tu * ((1.0 - c) + c * vu), tl * ((1.0 - c) + c * wake)};
}

constexpr int kPairs = kRotors / 2;
constexpr int kNewtonIterations = 30;
constexpr double kShareMin = 1e-9;  // σ stays inside (0, 1): both rotors of a free pair turn

}  // namespace

Thrusts coaxial_commands(const Thrusts& thrust, const CoaxialPairParams& p) {
  const double c = wake_development(p);
  Thrusts f = Thrusts::Zero();
  for (int j = 0; j < kRotors; j += 2) {
    const double tu = std::max(thrust[j], 0.0), tl = std::max(thrust[j + 1], 0.0), total = tu + tl;
    if (total <= 0.0) continue;
    if (tu <= 0.0 || tl <= 0.0) {  // a rotor alone is free: its command is its thrust
      f[j] = tu, f[j + 1] = tl;
      continue;
    }
    const PairAtShare s = pair_at_share(tl / total, c);
    f[j] = total * std::cbrt(s.upper.v * s.upper.v);
    f[j + 1] = total * std::cbrt(s.lower.v * s.lower.v);
  }
  return f;
}

SplitResult min_power_split_coaxial(const Effectiveness& a, const Thrusts& known_lambda,
                                    const Thrusts& allocated, const CoaxialPairParams& p, double thrust_max) {
  SplitResult out;
  out.thrust = allocated;
  const double c = wake_development(p);
  // The free pairs: their thrust P_k (held), share σ_k (moved), yaw coefficient b_k of the upper
  // rotor (the lower's is −b_k), normalised so the yaw constraint is in newtons.
  std::array<int, kPairs> rotor{};
  std::array<double, kPairs> total{}, share{}, b{};
  double b_scale = 0.0;
  for (int j = 0; j < kRotors; j += 2) b_scale = std::max(b_scale, std::abs(a(3, j)));
  if (b_scale <= 0.0) return out;
  int n = 0;
  double yaw = 0.0;
  for (int j = 0; j < kRotors; j += 2) {
    const double fu = allocated[j], fl = allocated[j + 1];
    if (known_lambda[j] != 1.0 || known_lambda[j + 1] != 1.0 || !(fu > 0.0) || !(fl > 0.0) ||
        a(3, j + 1) != -a(3, j))
      continue;
    const PairFactors f = pair_factors({fu, fl}, p);
    const double tu = fu * f.thrust.upper, tl = fl * f.thrust.lower;
    rotor[n] = j;
    total[n] = tu + tl;
    share[n] = tl / (tu + tl);
    b[n] = a(3, j) / b_scale;
    yaw += b[n] * (fu - fl);
    ++n;
  }
  if (n == 0) return out;

  // L = Σ P^1.5 φ(σ) − μ (Σ b P ψ(σ) − yaw): stationary in σ and μ.
  std::array<PairAtShare, kPairs> at{};
  std::array<double, kPairs> p15{};
  for (int k = 0; k < n; ++k) p15[k] = total[k] * std::sqrt(total[k]);
  const auto evaluate = [&] {
    for (int k = 0; k < n; ++k) at[k] = pair_at_share(share[k], c);
  };
  // ψ = f_u − f_l with f = (T w)^(2/3): the commands per unit of the pair's thrust.
  const auto psi = [&](int k) { return two_thirds_power(at[k].upper) - two_thirds_power(at[k].lower); };
  evaluate();
  double mu = 0.0;
  {
    double num = 0.0, den = 0.0;
    for (int k = 0; k < n; ++k) {
      const double jk = b[k] * total[k] * psi(k).d;
      num += p15[k] * (at[k].upper.d + at[k].lower.d) * jk;
      den += jk * jk;
    }
    if (den > 0.0) mu = num / den;
  }
  double yaw_scale = 0.0;
  for (int k = 0; k < n; ++k) yaw_scale += std::abs(b[k]) * total[k];
  for (int it = 0; it < kNewtonIterations; ++it) {
    std::array<double, kPairs> g{}, h{}, jac{};
    double residual = -yaw, jhj = 0.0, jhg = 0.0;
    for (int k = 0; k < n; ++k) {
      const Jet phi = at[k].upper + at[k].lower, s = psi(k);
      residual += b[k] * total[k] * s.v;
      jac[k] = b[k] * total[k] * s.d;
      g[k] = p15[k] * phi.d - mu * jac[k];
      h[k] = p15[k] * phi.dd - mu * b[k] * total[k] * s.dd;
      if (!(h[k] > 0.0)) return out;  // not a minimum along σ_k: keep the allocator's
      jhj += jac[k] * jac[k] / h[k];
      jhg += jac[k] * g[k] / h[k];
    }
    const double dmu = jhj > 0.0 ? (-residual + jhg) / jhj : 0.0;
    double alpha = 1.0, largest = 0.0;
    std::array<double, kPairs> step{};
    for (int k = 0; k < n; ++k) {
      step[k] = (-g[k] + jac[k] * dmu) / h[k];
      largest = std::max(largest, std::abs(step[k]));
      // Never more than half the way to a share's end.
      if (share[k] + step[k] < kShareMin) alpha = std::min(alpha, 0.5 * (share[k] - kShareMin) / -step[k]);
      if (share[k] + step[k] > 1.0 - kShareMin)
        alpha = std::min(alpha, 0.5 * (1.0 - kShareMin - share[k]) / step[k]);
    }
    for (int k = 0; k < n; ++k) share[k] += alpha * step[k];
    mu += alpha * dmu;
    evaluate();
    out.iterations = it + 1;
    // Quadratic convergence: a step this small leaves the next below round-off.
    if (alpha == 1.0 && largest <= 1e-12 && std::abs(residual) <= 1e-12 * yaw_scale) {
      out.converged = true;
      break;
    }
  }
  if (!out.converged) return out;
  Thrusts f = allocated;
  double before = 0.0, after = 0.0;
  for (int k = 0; k < n; ++k) {
    const int j = rotor[k];
    f[j] = total[k] * two_thirds_power(at[k].upper).v;
    f[j + 1] = total[k] * two_thirds_power(at[k].lower).v;
    if (f[j] > thrust_max || f[j + 1] > thrust_max) {
      out.converged = false;
      return out;
    }
    for (int r : {j, j + 1}) {
      before += allocated[r] * std::sqrt(allocated[r]);
      after += f[r] * std::sqrt(f[r]);
    }
  }
  if (!(after <= before)) {
    out.converged = false;
    return out;
  }
  out.thrust = f;
  return out;
}

}  // namespace octosim::sim
