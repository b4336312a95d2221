#include "control/biquad.hpp"

#include <charconv>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace octosim::control {

namespace {

/// The shortest text that reads back as x (control links no config, which has its own).
std::string text(double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

/// tan(π f / fs): the prewarped analog frequency (in units of 2 fs) the bilinear transform maps
/// onto f exactly.
double prewarped(const char* what, double f, double fs) {
  if (!(fs > 0.0) || !std::isfinite(fs))
    throw std::invalid_argument(std::string(what) + ": the sample rate must be positive");
  if (!(f > 0.0) || !(f < 0.5 * fs))
    throw std::invalid_argument(std::string(what) + ": " + text(f) +
                                " Hz is not inside (0, Nyquist = " + text(0.5 * fs) + " Hz)");
  return std::tan(std::numbers::pi * f / fs);
}

}  // namespace

Biquad Biquad::lowpass(double cutoff_hz, double sample_hz, double q) {
  const double k = prewarped("low-pass cutoff", cutoff_hz, sample_hz);
  if (!(q > 0.0) || !std::isfinite(q)) throw std::invalid_argument("low-pass: q must be positive");
  // H(s) = 1 / (s² + s/q + 1) with s = (1 − z⁻¹) / (k (1 + z⁻¹)).
  const double norm = 1.0 / (1.0 + k / q + k * k);
  const double b0 = k * k * norm;
  return Biquad(b0, 2.0 * b0, b0, 2.0 * (k * k - 1.0) * norm, (1.0 - k / q + k * k) * norm);
}

Biquad Biquad::notch(double centre_hz, double bandwidth_hz, double sample_hz) {
  const double k = prewarped("notch centre", centre_hz, sample_hz);
  if (!(bandwidth_hz > 0.0) || !std::isfinite(bandwidth_hz))
    throw std::invalid_argument("notch: the bandwidth must be positive, not " + text(bandwidth_hz) + " Hz");
  const double q = centre_hz / bandwidth_hz;
  // H(s) = (s² + 1) / (s² + s/q + 1), the same substitution.
  const double norm = 1.0 / (1.0 + k / q + k * k);
  const double b0 = (1.0 + k * k) * norm;
  const double b1 = 2.0 * (k * k - 1.0) * norm;
  return Biquad(b0, b1, b0, b1, (1.0 - k / q + k * k) * norm);
}

void Biquad::reset(double x) {
  // Both kinds pass DC with gain 1. (b0 + b1 + b2) / (1 + a1 + a2) says so too, but as 4k²/4k²
  // out of terms near 2 and 1: for a cutoff far below the sample rate it cancels to 0/0.
  const double y = x;
  z2_ = b2_ * x - a2_ * y;
  z1_ = b1_ * x - a1_ * y + z2_;
}

}  // namespace octosim::control
