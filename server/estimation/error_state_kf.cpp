#include "estimation/error_state_kf.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace octosim::estimation {

namespace {

Eigen::Matrix3d skew(const Vec3& v) {
  Eigen::Matrix3d s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

double wrap_pi(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

}  // namespace

Quat ErrorStateKf::exp(const Vec3& rotvec) {
  const double angle = rotvec.norm();
  if (angle < 1e-12) return Quat(1.0, 0.5 * rotvec.x(), 0.5 * rotvec.y(), 0.5 * rotvec.z()).normalized();
  return Quat(Eigen::AngleAxisd(angle, rotvec / angle));
}

Vec3 ErrorStateKf::log(const Quat& q) {
  const Eigen::AngleAxisd aa(q);
  return aa.angle() * aa.axis();
}

Vec3 ErrorStateKf::euler(const Quat& q) {
  const Eigen::Matrix3d r = q.toRotationMatrix();
  return {std::atan2(r(2, 1), r(2, 2)), -std::asin(std::clamp(r(2, 0), -1.0, 1.0)),
          std::atan2(r(1, 0), r(0, 0))};
}

Vec3 ErrorStateKf::euler_rates(const Vec3& e, const Vec3& w) {
  // ω = [1 0 −sθ; 0 cφ sφcθ; 0 −sφ cφcθ] (φ̇, θ̇, ψ̇), inverted.
  const double sp = std::sin(e[0]), cp = std::cos(e[0]), ct = std::cos(e[1]), tt = std::tan(e[1]);
  const double a = w.y() * sp + w.z() * cp;
  return {w.x() + a * tt, w.y() * cp - w.z() * sp, a / ct};
}

ErrorStateKf::ErrorStateKf(const EskfNoise& noise) : noise_(noise) {
  if (noise.max_delay_steps < 0) throw std::invalid_argument("max_delay_steps must be >= 0");
  hist_p_.assign(static_cast<std::size_t>(noise.max_delay_steps + 1), Vec3::Zero());
  hist_v_.assign(hist_p_.size(), Vec3::Zero());
}

void ErrorStateKf::initialize(const NavState& x0, const Covariance& p0) {
  x_ = x0;
  p_ = p0;
  steps_ = 0;
  std::fill(hist_p_.begin(), hist_p_.end(), x0.p);
  std::fill(hist_v_.begin(), hist_v_.end(), x0.v);
}

void ErrorStateKf::predict(const Vec3& gyro, const Vec3& accel, double dt) {
  omega_ = gyro - x_.bg;
  force_ = accel - x_.ba;
  const Eigen::Matrix3d r = x_.q.toRotationMatrix();
  const Quat dq = exp(omega_ * dt);
  const Quat q_mid = x_.q * exp(0.5 * dt * omega_);
  accel_i_ = q_mid * force_ + Vec3(0.0, 0.0, -noise_.g);
  x_.p += x_.v * dt + 0.5 * dt * dt * accel_i_;
  x_.v += accel_i_ * dt;
  x_.q = (x_.q * dq).normalized();

  // P ← F P Fᵀ + Q, F sparse: written block by block as F = I + D.
  Covariance f = Covariance::Identity();
  f.block<3, 3>(kP, kV).diagonal().setConstant(dt);
  f.block<3, 3>(kV, kTheta) = -r * skew(force_) * dt;
  f.block<3, 3>(kV, kBa) = -r * dt;
  f.block<3, 3>(kTheta, kTheta) = dq.toRotationMatrix().transpose();
  f.block<3, 3>(kTheta, kBg).diagonal().setConstant(-dt);
  p_ = (f * p_ * f.transpose()).eval();
  const double na = noise_.accel_noise_density, ng = noise_.gyro_noise_density;
  for (int i = 0; i < 3; ++i) {
    p_(kV + i, kV + i) += na * na * dt;
    p_(kTheta + i, kTheta + i) += ng * ng * dt;
    p_(kBg + i, kBg + i) += noise_.gyro_bias_walk * noise_.gyro_bias_walk * dt;
    p_(kBa + i, kBa + i) += noise_.accel_bias_walk * noise_.accel_bias_walk * dt;
  }
  p_(kBb, kBb) += noise_.baro_drift * noise_.baro_drift * dt;
  ++steps_;
  const std::size_t at = static_cast<std::size_t>(steps_ % static_cast<long long>(hist_p_.size()));
  hist_p_[at] = x_.p;
  hist_v_[at] = x_.v;
}

void ErrorStateKf::scalar_update(const Row& h, double innovation, double r) {
  const ErrorVector pht = p_ * h.transpose();
  const double s = h.dot(pht) + r;
  if (!(s > 0.0)) return;
  const ErrorVector k = pht / s;
  const Covariance a = Covariance::Identity() - k * h;
  p_ = (a * p_ * a.transpose()).eval() + (r * k) * k.transpose();
  inject(k * innovation);
}

void ErrorStateKf::inject(const ErrorVector& dx) {
  const Vec3 dp = dx.segment<3>(kP), dv = dx.segment<3>(kV), dth = dx.segment<3>(kTheta);
  x_.p += dp;
  x_.v += dv;
  x_.q = (x_.q * exp(dth)).normalized();
  x_.bg += dx.segment<3>(kBg);
  x_.ba += dx.segment<3>(kBa);
  x_.bb += dx[kBb];
  for (auto& p : hist_p_) p += dp;
  for (auto& v : hist_v_) v += dv;
  // Reset (Solà eq. 287): only the attitude rows and columns change.
  const Eigen::Matrix3d g = Eigen::Matrix3d::Identity() - skew(0.5 * dth);
  p_.middleRows<3>(kTheta) = (g * p_.middleRows<3>(kTheta)).eval();
  p_.middleCols<3>(kTheta) = (p_.middleCols<3>(kTheta) * g.transpose()).eval();
}

void ErrorStateKf::update_position(const Vec3& z, const Vec3& std, int delay) {
  const int d = std::clamp(delay, 0, static_cast<int>(std::min<long long>(steps_, noise_.max_delay_steps)));
  const auto n = static_cast<long long>(hist_p_.size());
  const std::size_t at = static_cast<std::size_t>(((steps_ - d) % n + n) % n);
  for (int i = 0; i < 3; ++i) {  // each injection moves hist_p_[at] too: read it afresh
    Row h = Row::Zero();
    h[kP + i] = 1.0;
    scalar_update(h, z[i] - hist_p_[at][i], std[i] * std[i]);
  }
}

void ErrorStateKf::update_velocity(const Vec3& z, double std, int delay) {
  const int d = std::clamp(delay, 0, static_cast<int>(std::min<long long>(steps_, noise_.max_delay_steps)));
  const auto n = static_cast<long long>(hist_v_.size());
  const std::size_t at = static_cast<std::size_t>(((steps_ - d) % n + n) % n);
  for (int i = 0; i < 3; ++i) {
    Row h = Row::Zero();
    h[kV + i] = 1.0;
    scalar_update(h, z[i] - hist_v_[at][i], std * std);
  }
}

void ErrorStateKf::update_baro(double z, double std) {
  Row h = Row::Zero();
  h[kP + 2] = 1.0;
  h[kBb] = 1.0;
  scalar_update(h, z - (x_.p.z() + x_.bb), std * std);
}

void ErrorStateKf::update_heading(double psi, double std) {
  const Eigen::Matrix3d r = x_.q.toRotationMatrix();
  const double r00 = r(0, 0), r10 = r(1, 0), n = r00 * r00 + r10 * r10;
  if (!(n > 1e-9)) return;  // pitched ±90°: no heading
  const Vec3 d00(0.0, -r(0, 2), r(0, 1)), d10(0.0, -r(1, 2), r(1, 1));
  Row h = Row::Zero();
  h.segment<3>(kTheta) = ((r00 * d10 - r10 * d00) / n).transpose();
  scalar_update(h, wrap_pi(psi - std::atan2(r10, r00)), std * std);
}

}  // namespace octosim::estimation
