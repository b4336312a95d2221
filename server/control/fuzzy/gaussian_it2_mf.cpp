#include "control/fuzzy/gaussian_it2_mf.hpp"

#include <cmath>
#include <stdexcept>

namespace octosim::control {

GaussianIt2Mf::GaussianIt2Mf(double centre, double sigma, const Footprint& footprint)
    : centre_(centre), sigma_(sigma), half_spread_(0.0) {
  if (!std::isfinite(centre)) throw std::invalid_argument("GaussianIt2Mf: centre must be finite");
  if (!(sigma > 0.0) || !std::isfinite(sigma)) {
    throw std::invalid_argument("GaussianIt2Mf: sigma must be positive and finite");
  }
  double sigma_upper = sigma, sigma_lower = sigma;
  if (footprint.type1) {
    shape_ = Shape::type1;
  } else {
    switch (footprint.fou) {
      case Fou::scaled:
        shape_ = Shape::scaled;
        break;
      case Fou::uncertain_sigma:
        if (!(footprint.delta >= 0.0 && footprint.delta < 1.0)) {
          throw std::invalid_argument("GaussianIt2Mf: fou_delta must be in [0, 1) for uncertain_sigma");
        }
        shape_ = Shape::uncertain_sigma;
        sigma_upper = sigma * (1.0 + footprint.delta);
        sigma_lower = sigma * (1.0 - footprint.delta);
        break;
      case Fou::uncertain_mean:
        if (!(footprint.delta >= 0.0) || !std::isfinite(footprint.delta)) {
          throw std::invalid_argument("GaussianIt2Mf: fou_delta must be finite and >= 0 for uncertain_mean");
        }
        shape_ = Shape::uncertain_mean;
        half_spread_ = footprint.delta * sigma;
        break;
      default:
        throw std::invalid_argument("GaussianIt2Mf: unknown footprint");
    }
  }
  k_upper_ = -0.5 / (sigma_upper * sigma_upper);
  k_lower_ = -0.5 / (sigma_lower * sigma_lower);
}

std::optional<GaussianExponents> GaussianIt2Mf::gaussian_exponents() const {
  switch (shape_) {
    case Shape::type1:
      return GaussianExponents{k_upper_, k_upper_, 1.0, true};
    case Shape::scaled:
      return GaussianExponents{k_upper_, k_upper_, kScaledLowerHeight, true};
    case Shape::uncertain_sigma:
      return GaussianExponents{k_upper_, k_lower_, 1.0, false};
    case Shape::uncertain_mean:
      break;
  }
  return std::nullopt;
}

Membership GaussianIt2Mf::membership(double x) const {
  const LogMembership m = log_membership(x);
  return {m.lower_height * std::exp(m.lower), std::exp(m.upper)};
}

}  // namespace octosim::control
