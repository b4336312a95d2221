#include "sim/feasibility.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

namespace octosim::sim {

namespace {
constexpr double kWorking = 1e-12;    // λ_j below it: the rotor gives nothing
constexpr double kDegenerate = 1e-9;  // |n| of three nearly dependent planes, relative
constexpr double kParallel = 1e-12;   // |w·n| below it: the vertex is at infinity
}  // namespace

Vec4 needed_wrench(const PlantParams& p, const Vec3& ref_vel, const Vec3& ref_acc, double yaw_acc,
                   const DisturbanceSample& d) {
  const double wind_scale = d.wind_is_force ? 1.0 / p.mass : 1.0;
  const Vec3 drag(p.K1 * ref_vel[0], p.K2 * ref_vel[1], p.K3 * ref_vel[2]);
  const Vec3 force = p.mass * (ref_acc + Vec3(0, 0, p.g) - wind_scale * d.wind - d.gust) + drag;
  return {force.norm(), -p.Ix * d.torque[0], -p.Iy * d.torque[1], p.Iz * (yaw_acc - d.torque[2])};
}

WrenchCapacity::WrenchCapacity(const Effectiveness& a, double thrust_max)
    : a_(a), thrust_max_(thrust_max), support_limit_(thrust_max) {
  rebuild();
}

void WrenchCapacity::set_lambda(const Thrusts& lambda) {
  bool same_set = true;
  for (int j = 0; j < kRotors; ++j)
    same_set = same_set && ((lambda[j] > kWorking) == (lambda_[j] > kWorking));
  lambda_ = lambda;
  if (!same_set) {
    rebuild();
    return;
  }
  for (Vertex& v : vertices_) {  // the same planes, other weights
    v.up = v.down = 0.0;
    for (int j = 0; j < kRotors; ++j) {
      const double s = lambda_[j] * support_limit_ * a_.col(j).dot(v.n);
      (s > 0 ? v.up : v.down) += std::abs(s);
    }
  }
}

void WrenchCapacity::set_thrust_max(double thrust_max) {
  thrust_max_ = thrust_max;  // the supports scale with it: check() applies the ratio
}

Effectiveness air_effectiveness(const Effectiveness& a, const Thrusts& thrust_factor) {
  Effectiveness out = a;
  out.topRows<3>() = a.topRows<3>() * thrust_factor.asDiagonal();
  return out;
}

void WrenchCapacity::rebuild() {
  std::vector<Vec4> planes;
  Eigen::Matrix<double, 4, Eigen::Dynamic> working(4, 0);
  for (int j = 0; j < kRotors; ++j)
    if (lambda_[j] > kWorking) {
      planes.push_back(a_.col(j).normalized());
      working.conservativeResize(4, working.cols() + 1);
      working.col(working.cols() - 1) = a_.col(j);
    }
  null_.clear();
  if (working.cols() == 0) {
    for (int i = 0; i < 4; ++i) null_.push_back(Vec4::Unit(i));
  } else {
    const Eigen::FullPivLU<Eigen::Matrix<double, Eigen::Dynamic, 4>> lu(working.transpose());
    const Eigen::Matrix<double, 4, Eigen::Dynamic> k = lu.kernel();
    if (lu.rank() < 4)
      for (int c = 0; c < k.cols(); ++c) null_.push_back(k.col(c).normalized());
  }
  for (const Vec4& n : null_) planes.push_back(n);  // so the arrangement has vertices
  vertices_.clear();
  const std::size_t p = planes.size();
  for (std::size_t i = 0; i < p; ++i)
    for (std::size_t j = i + 1; j < p; ++j)
      for (std::size_t k = j + 1; k < p; ++k) {
        Eigen::Matrix<double, 3, 4> m;
        m.row(0) = planes[i].transpose();
        m.row(1) = planes[j].transpose();
        m.row(2) = planes[k].transpose();
        const Eigen::FullPivLU<Eigen::Matrix<double, 3, 4>> lu(m);
        if (lu.rank() < 3) continue;
        Vec4 n = lu.kernel().col(0);
        if (n.norm() < kDegenerate) continue;
        vertices_.push_back({n.normalized(), 0.0, 0.0});
      }
  set_lambda(lambda_);  // fills up and down
}

Feasibility WrenchCapacity::check(const Vec4& w) const {
  Feasibility f;
  f.needed = w[0];
  if (w.squaredNorm() == 0.0) {
    f.capacity = std::numeric_limits<double>::infinity();
    return f;
  }
  for (const Vec4& n : null_)  // the rotors cannot act along n at all
    if (std::abs(w.dot(n)) > kParallel * w.norm()) return f;
  double best = std::numeric_limits<double>::infinity();
  for (const Vertex& v : vertices_) {
    const double s = w.dot(v.n);
    if (std::abs(s) <= kParallel * w.norm()) continue;
    best = std::min(best, s > 0 ? v.up / s : v.down / -s);
  }
  // Exactly best while the limit is the one the supports were computed at (1.0 times).
  f.capacity = best * (thrust_max_ / support_limit_);
  return f;
}

Feasibility check_wrench(const Effectiveness& a, const Thrusts& lambda, double thrust_max, const Vec4& w) {
  WrenchCapacity c(a, thrust_max);
  c.set_lambda(lambda);
  return c.check(w);
}

}  // namespace octosim::sim
