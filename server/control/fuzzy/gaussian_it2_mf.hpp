#pragma once
/// Interval type-2 Gaussian membership function, (21), with the footprints of uncertainty of
/// docs/model.md §5 (controller.fou, controller.fou_delta).

#include <cmath>
#include <optional>

#include "control/controller_config.hpp"

namespace octosim::control {

/// The shape of the footprint of uncertainty. `type1` makes lower = upper (the nominal Gaussian,
/// whatever `fou` says): the t1_adaptive controller of §9.
struct Footprint {
  Fou fou = Fou::scaled;
  double delta = 0.2;  // controller.fou_delta: relative spread of σ or of the centre
  bool type1 = false;
};

/// The memberships as exponents: μ̄ = exp(upper), μ̲ = lower_height · exp(lower). Kept as logs
/// so that the firing of a rule far from the input is a finite exponent, not an underflowed 0
/// (§5 "Numerics"); the constant height of `scaled` is kept out of the exponent so that μ̲/μ̄ is
/// exactly 0.8 however large the exponents get.
struct LogMembership {
  double lower;
  double upper;
  double lower_height = 1.0;
};

/// Memberships themselves (for tests and plots; they underflow far from the centre).
struct Membership {
  double lower;
  double upper;
};

/// The exponents of a footprint whose memberships are both Gaussians around the centre:
/// log μ̄ = k_upper (x − c)², log μ̲ = log(lower_height) + k_lower (x − c)².
struct GaussianExponents {
  double k_upper;
  double k_lower;
  double lower_height;
  bool shared;  ///< k_lower == k_upper (type-1 and `scaled`): μ̲ = lower_height · μ̄
};

/// Upper MF μ̄(x) and lower MF μ̲(x) ≤ μ̄(x) around centre c with width σ:
/// - scaled (the paper, (21)): μ̄ = exp(−½((x−c)/σ)²), μ̲ = 0.8 μ̄;
/// - uncertain_sigma: μ̄ the Gaussian of width σ(1+δ), μ̲ that of width σ(1−δ);
/// - uncertain_mean: centre uncertain in [c−δσ, c+δσ]; μ̄ is 1 between the two centres and the
///   nearer Gaussian outside, μ̲ the smaller (farther) of the two Gaussians.
class GaussianIt2Mf {
 public:
  /// Height of the lower MF of the paper's `scaled` footprint, (21).
  static constexpr double kScaledLowerHeight = 0.8;

  /// @throws std::invalid_argument unless c is finite, σ > 0 and finite, and δ is in [0, 1)
  /// for uncertain_sigma (the lower width must stay positive) or finite and ≥ 0 for
  /// uncertain_mean.
  GaussianIt2Mf(double centre, double sigma, const Footprint& footprint);

  LogMembership log_membership(double x) const;
  Membership membership(double x) const;

  /// The exponents, unless the footprint is uncertain_mean (flat-topped, not a Gaussian).
  std::optional<GaussianExponents> gaussian_exponents() const;

  double centre() const { return centre_; }
  double sigma() const { return sigma_; }

 private:
  enum class Shape { type1, scaled, uncertain_sigma, uncertain_mean };
  Shape shape_;
  double centre_;
  double sigma_;
  double k_upper_;      // −½/σ_upper², so that log μ̄ = k_upper (x − c)²
  double k_lower_;      // −½/σ_lower²
  double half_spread_;  // δσ, uncertain_mean
};

// Inline: the FLS calls it 14 times a firing, in the control loop.
inline LogMembership GaussianIt2Mf::log_membership(double x) const {
  const double d = x - centre_;
  switch (shape_) {
    case Shape::type1: {
      const double u = k_upper_ * d * d;
      return {u, u};
    }
    case Shape::scaled: {
      const double u = k_upper_ * d * d;  // (21)
      return {u, u, kScaledLowerHeight};
    }
    case Shape::uncertain_sigma:
      return {k_lower_ * d * d, k_upper_ * d * d};
    case Shape::uncertain_mean: {
      // Distance to the nearer and the farther of the centres c ± δσ.
      const double ad = std::fabs(d);
      const double near = ad > half_spread_ ? ad - half_spread_ : 0.0;
      const double far = ad + half_spread_;
      return {k_lower_ * far * far, k_upper_ * near * near};
    }
  }
  return {0.0, 0.0};  // unreachable: every shape is handled above
}

}  // namespace octosim::control
