#include "control/nominal_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace octosim::control {
namespace {

constexpr double kTol = 1e-12;

TEST(NominalModelTest, TermsOfEq47) {
  Prior p;
  p.Ix = 0.04;
  p.Iy = 0.05;
  p.Iz = 0.08;
  Measurement m;
  m.v = {0, 0, 0, 0, 0, 0, 0.2, 0.3, -0.1, 0.7, 0.5, -1.1};
  const double dphi = 0.3, dtheta = 0.7, dpsi = -1.1;

  NominalTerms t = nominal_terms(Axis::x, m, 20.0, p);
  EXPECT_NEAR(t.f, 0.0, kTol);
  EXPECT_NEAR(t.g, 20.0 / 1.6, kTol);
  t = nominal_terms(Axis::z, m, 20.0, p);
  EXPECT_NEAR(t.f, -9.81, kTol);
  EXPECT_NEAR(t.g, std::cos(0.2) * std::cos(-0.1) / 1.6, kTol);
  t = nominal_terms(Axis::phi, m, 20.0, p);
  EXPECT_NEAR(t.f, (0.05 - 0.08) / 0.04 * dtheta * dpsi, kTol);
  EXPECT_NEAR(t.g, 1.0 / 0.04, kTol);
  t = nominal_terms(Axis::theta, m, 20.0, p);
  EXPECT_NEAR(t.f, (0.08 - 0.04) / 0.05 * dphi * dpsi, kTol);
  EXPECT_NEAR(t.g, 1.0 / 0.05, kTol);
  t = nominal_terms(Axis::psi, m, 20.0, p);
  EXPECT_NEAR(t.f, (0.04 - 0.05) / 0.08 * dphi * dtheta, kTol);
  EXPECT_NEAR(t.g, 1.0 / 0.08, kTol);
}

TEST(NominalModelTest, GainsStayAwayFromZero) {
  Prior p;
  Measurement m;
  EXPECT_NEAR(nominal_terms(Axis::y, m, 0.0, p).g, 0.1 * 9.81, kTol);  // on the ground, no thrust yet
  m.v[6] = 1.5;                                                        // rolled almost on its side
  EXPECT_NEAR(nominal_terms(Axis::z, m, 0.0, p).g, 0.5 / 1.6, kTol);
}

}  // namespace
}  // namespace octosim::control
