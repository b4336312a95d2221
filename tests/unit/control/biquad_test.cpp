#include "control/biquad.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

namespace octosim::control {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kFs = 1000.0;  // [Hz], the control rate of every preset

/// The analog prototype evaluated where the bilinear transform with prewarping maps f:
/// r = tan(π f / fs) / tan(π fc / fs) (the filter is exact at fc by construction).
double warped_ratio(double f, double fc) {
  return std::tan(kPi * f / kFs) / std::tan(kPi * fc / kFs);
}
std::complex<double> butterworth(double f, double fc) {
  const double r = warped_ratio(f, fc);
  return 1.0 / std::complex<double>(1.0 - r * r, std::sqrt(2.0) * r);
}
std::complex<double> notch(double f, double f0, double bw) {
  const double r = warped_ratio(f, f0);
  return (1.0 - r * r) / std::complex<double>(1.0 - r * r, r * bw / f0);
}

/// The filter's gain and phase at f, measured: a unit sine run for 2 s to settle, then the
/// output's projection on sin and cos over a whole number of periods (4 s).
std::complex<double> measured(Biquad filter, double f) {
  const int settle = static_cast<int>(2.0 * kFs), n = static_cast<int>(4.0 * kFs);
  double s = 0.0, c = 0.0;
  for (int k = 0; k < settle + n; ++k) {
    const double w = 2.0 * kPi * f * k / kFs;
    const double y = filter.apply(std::sin(w));
    if (k >= settle) {
      s += y * std::sin(w);
      c += y * std::cos(w);
    }
  }
  // y = |H| sin(w + φ) = |H| (cos φ sin w + sin φ cos w)
  return {2.0 * s / n, 2.0 * c / n};
}

TEST(BiquadTest, LowpassMatchesTheButterworthResponse) {
  for (double fc : {5.0, 30.0, 120.0}) {
    for (double f : {0.25, 1.0, 2.5, 10.0, 30.0, 60.0, 100.0, 250.0, 400.0}) {
      const std::complex<double> want = butterworth(f, fc);
      const std::complex<double> got = measured(Biquad::lowpass(fc, kFs), f);
      EXPECT_NEAR(std::abs(got), std::abs(want), 1e-6 + 1e-4 * std::abs(want)) << "fc=" << fc << " f=" << f;
      if (std::abs(want) > 1e-4) {
        EXPECT_NEAR(std::arg(got), std::arg(want), 1e-4) << "fc=" << fc << " f=" << f;
      }
    }
  }
}

TEST(BiquadTest, LowpassIsMinusThreeDecibelsAtTheCutoffAndUnityAtDc) {
  for (double fc : {5.0, 40.0, 200.0}) {
    EXPECT_NEAR(std::abs(measured(Biquad::lowpass(fc, kFs), fc)), 1.0 / std::sqrt(2.0), 1e-4) << fc;
    EXPECT_NEAR(std::arg(measured(Biquad::lowpass(fc, kFs), fc)), -kPi / 2.0, 1e-4) << fc;
    Biquad lp = Biquad::lowpass(fc, kFs);
    double y = 0.0;
    for (int k = 0; k < 10000; ++k) y = lp.apply(3.25);
    EXPECT_NEAR(y, 3.25, 1e-12) << fc;
    const Biquad d = Biquad::lowpass(fc, kFs);
    EXPECT_NEAR((d.b0() + d.b1() + d.b2()) / (1.0 + d.a1() + d.a2()), 1.0, 1e-12) << fc;
  }
}

TEST(BiquadTest, NotchMatchesItsAnalogPrototype) {
  for (const auto& [f0, bw] : {std::pair{80.0, 20.0}, std::pair{150.0, 60.0}}) {
    for (double f : {1.0, 20.0, 50.0, 70.0, 75.0, 90.0, 120.0, 200.0, 350.0}) {
      const std::complex<double> want = notch(f, f0, bw);
      const std::complex<double> got = measured(Biquad::notch(f0, bw, kFs), f);
      EXPECT_NEAR(std::abs(got), std::abs(want), 1e-6 + 1e-4 * std::abs(want)) << "f0=" << f0 << " f=" << f;
      if (std::abs(want) > 1e-3) {
        EXPECT_NEAR(std::arg(got), std::arg(want), 1e-4) << "f0=" << f0 << " f=" << f;
      }
    }
  }
}

TEST(BiquadTest, NotchRemovesItsCentreAndPassesDc) {
  Biquad n = Biquad::notch(80.0, 20.0, kFs);
  EXPECT_LT(std::abs(measured(n, 80.0)), 1e-6);  // the zero of (s² + 1) on the unit circle
  EXPECT_NEAR((n.b0() + n.b1() + n.b2()) / (1.0 + n.a1() + n.a2()), 1.0, 1e-12);
  // Deep: a sine a twentieth of the bandwidth off the centre is still attenuated by over 16 dB.
  EXPECT_LT(std::abs(measured(n, 81.0)), 0.15);
}

TEST(BiquadTest, ResetStartsAtSteadyState) {
  for (Biquad f : {Biquad::lowpass(20.0, kFs), Biquad::notch(60.0, 15.0, kFs)}) {
    f.reset(-1.5);
    for (int k = 0; k < 5; ++k) EXPECT_NEAR(f.apply(-1.5), -1.5, 1e-12);
  }
}

// A cutoff far below the sample rate: the DC gain computed from the coefficients is 0/0 there
// (it once made the first output NaN), the filter itself is only very slow.
TEST(BiquadTest, ResetHoldsSteadyStateForACutoffFarBelowTheRate) {
  for (const double fc : {1e-9, 1e-6, 1e-3}) {
    Biquad f = Biquad::lowpass(fc, kFs);
    f.reset(2.0);
    for (int k = 0; k < 1000; ++k) ASSERT_NEAR(f.apply(2.0), 2.0, 1e-9) << fc << " Hz, step " << k;
    // And a step from there barely moves it in a second.
    double y = 0.0;
    for (int k = 0; k < 1000; ++k) y = f.apply(3.0);
    EXPECT_TRUE(std::isfinite(y));
    EXPECT_LT(y - 2.0, 0.01) << fc << " Hz";
  }
}

TEST(BiquadTest, DefaultIsPassThrough) {
  Biquad f;
  for (double x : {0.0, 1.0, -3.5, 1e-300, 7.25e10}) EXPECT_EQ(f.apply(x), x);
}

TEST(BiquadTest, RejectsFrequenciesOutsideNyquist) {
  EXPECT_THROW(Biquad::lowpass(0.0, kFs), std::invalid_argument);
  EXPECT_THROW(Biquad::lowpass(500.0, kFs), std::invalid_argument);
  EXPECT_THROW(Biquad::lowpass(-1.0, kFs), std::invalid_argument);
  EXPECT_THROW(Biquad::lowpass(10.0, 0.0), std::invalid_argument);
  EXPECT_THROW(Biquad::lowpass(10.0, kFs, 0.0), std::invalid_argument);
  EXPECT_THROW(Biquad::notch(600.0, 10.0, kFs), std::invalid_argument);
  EXPECT_THROW(Biquad::notch(60.0, 0.0, kFs), std::invalid_argument);
  try {
    Biquad::lowpass(700.0, kFs);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("700 Hz"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("500 Hz"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace octosim::control
