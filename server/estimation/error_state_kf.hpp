#pragma once
/// An error-state extended Kalman filter (ESKF) of position, velocity, attitude and the IMU
/// biases, driven by the IMU and corrected by position (GNSS or motion capture), GNSS velocity,
/// barometric height and magnetometer heading. [Solà 2017]: J. Solà, "Quaternion kinematics for
/// the error-state Kalman filter", arXiv:1711.02508, §5 (local angular error, §5.3.3 and §6).
///
/// Why an ESKF rather than a UKF: the attitude error is kept as a 3-vector δθ about the nominal
/// quaternion, so the covariance is minimal (no unit-norm constraint in it), the error stays small
/// and near the origin where the linearisation is exact to first order, and each step is a few
/// fixed-size 16×16 products, where a UKF would push 33 sigma points through the kinematics at
/// the 1 kHz IMU rate. PX4's EKF2 makes the same choice.
///
/// Nominal state x = (p, v, q, b_g, b_a, b_b) [p, v inertial with z up; q body → inertial;
/// b_g, b_a the gyroscope and accelerometer biases; b_b the barometer's offset]. Error state
/// δx = (δp, δv, δθ, δb_g, δb_a, δb_b) ∈ R^16, with q_true = q ⊗ Exp(δθ) (local error).
///
/// Prediction with the IMU (ω_m, a_m) over dt [Solà eqs. 260, 269-270]:
///     ω = ω_m − b_g,  a = a_m − b_a,  R = R(q),  R_mid = R(q ⊗ Exp(ω dt/2))
///     p ← p + v dt + ½ (R_mid a + g) dt²,   v ← v + (R_mid a + g) dt,   q ← q ⊗ Exp(ω dt)
///     P ← F P Fᵀ + Q, F = I except
///       F_pv = I dt,  F_vθ = −R [a]× dt,  F_va = −R dt,  F_θθ = Exp(ω dt)ᵀ,  F_θg = −I dt
///     Q = diag(0, σ_a² dt I, σ_g² dt I, w_g² dt I, w_a² dt I, w_b² dt)
///   (σ_a, σ_g the noise densities, w the bias random walks: the same units as the sensors').
///   R_mid integrates the mean specific force of a delta-velocity IMU without a half-step lag.
/// Correction, one scalar component at a time (R diagonal), z = h(x) + noise [Solà §6.1]:
///     K = P hᵀ / (h P hᵀ + r),  δx̂ = K (z − h(x̂)),  P ← (I − K h) P (I − K h)ᵀ + K r Kᵀ (Joseph)
///   position: h = e_p;  velocity: h = e_v;  barometer: z = p_z + b_b;
///   heading: ψ = atan2(R_10, R_00), ∂ψ/∂δθ = (R_00 ∂R_10 − R_10 ∂R_00) / (R_00² + R_10²) with
///   ∂R_i0/∂δθ = (0, −R_i2, R_i1), the innovation wrapped to (−π, π].
///   A measurement `delay` steps old is compared with the nominal state of that step, kept in a
///   ring buffer, and corrects the present state (the error is taken as unchanged over the delay:
///   exact for position and velocity biases, an approximation for the rest).
/// Injection and reset [Solà eqs. 282-287]: x ← x ⊕ δx̂ (q ← q ⊗ Exp(δθ̂)), P ← G P Gᵀ with
///   G = I except G_θθ = I − [½ δθ̂]×.
///
/// Everything is fixed-size; nothing allocates after construction.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace octosim::estimation {

inline constexpr int kErrorStates = 16;
/// The error state's blocks: the first 15 are the classic inertial ones (NEES is taken on them).
enum ErrorIndex : int { kP = 0, kV = 3, kTheta = 6, kBg = 9, kBa = 12, kBb = 15 };
inline constexpr int kCoreStates = 15;

using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;
using Covariance = Eigen::Matrix<double, kErrorStates, kErrorStates>;
using ErrorVector = Eigen::Matrix<double, kErrorStates, 1>;

struct NavState {
  Vec3 p = Vec3::Zero(), v = Vec3::Zero();
  Quat q = Quat::Identity();
  Vec3 bg = Vec3::Zero(), ba = Vec3::Zero();
  double bb = 0.0;
};

/// The filter's model of its sensors (a real flight controller is configured with its sensors'
/// datasheet figures; the engine fills this from the sensor config, bounded below so that a
/// sensor said to be noise-free cannot make P singular).
struct EskfNoise {
  double gyro_noise_density = 0.0;   // [rad/s/√Hz]
  double accel_noise_density = 0.0;  // [m/s²/√Hz]
  double gyro_bias_walk = 0.0;       // [rad/s/√s]
  double accel_bias_walk = 0.0;      // [m/s²/√s]
  double baro_drift = 0.0;           // [m/√s]
  double g = 9.81;                   // [m/s²]
  int max_delay_steps = 0;           // the oldest measurement it will be given
};

class ErrorStateKf {
 public:
  explicit ErrorStateKf(const EskfNoise& noise);

  void initialize(const NavState& x0, const Covariance& p0);
  /// One IMU step of length dt: the mean rate and specific force over it (body frame).
  void predict(const Vec3& gyro, const Vec3& accel, double dt);
  /// Position measured `delay` steps ago (z up), σ per axis.
  void update_position(const Vec3& z, const Vec3& std, int delay);
  void update_velocity(const Vec3& z, double std, int delay);
  /// Barometric height: z = p_z + b_b.
  void update_baro(double z, double std);
  /// Magnetic heading (the ZYX yaw), [rad].
  void update_heading(double psi, double std);

  const NavState& state() const { return x_; }
  const Covariance& covariance() const { return p_; }
  /// The last IMU step's bias-corrected rate and specific force (body frame): what a fault
  /// detector compares with the accelerations the commanded thrusts predict.
  const Vec3& rate() const { return omega_; }
  const Vec3& specific_force() const { return force_; }
  /// Inertial acceleration of the last step, R_mid (a_m − b_a) + g.
  const Vec3& acceleration() const { return accel_i_; }

  /// ZYX Euler angles (φ, θ, ψ) of a rotation, the attitude of (47).
  static Vec3 euler(const Quat& q);
  /// Euler angle rates (φ̇, θ̇, ψ̇) from the body rate ω at Euler angles e (ZYX).
  static Vec3 euler_rates(const Vec3& e, const Vec3& omega);
  /// Exp of a rotation vector.
  static Quat exp(const Vec3& rotvec);
  /// Log of a unit quaternion: the rotation vector.
  static Vec3 log(const Quat& q);

 private:
  using Row = Eigen::Matrix<double, 1, kErrorStates>;
  void scalar_update(const Row& h, double innovation, double r);
  void inject(const ErrorVector& dx);

  EskfNoise noise_;
  NavState x_;
  Covariance p_ = Covariance::Identity();
  Vec3 omega_ = Vec3::Zero(), force_ = Vec3::Zero(), accel_i_ = Vec3::Zero();
  // The nominal p and v of the last max_delay_steps + 1 steps (sized once).
  std::vector<Vec3> hist_p_, hist_v_;
  long long steps_ = 0;
};

}  // namespace octosim::estimation
