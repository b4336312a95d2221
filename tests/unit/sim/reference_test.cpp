#include "sim/reference.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace octosim::sim {
namespace {

// Velocity is the derivative of position and acceleration that of velocity (central
// differences), and nothing jumps between neighbouring samples.
void expect_c2(const Reference& r, double t_end) {
  const double h = 1e-4;
  for (double t = h; t < t_end; t += 0.0137) {
    const ReferenceSample a = r.at(t - h), b = r.at(t), c = r.at(t + h);
    for (int i = 0; i < kRefAxes; ++i) {
      EXPECT_NEAR((c.pos[i] - a.pos[i]) / (2 * h), b.vel[i], 1e-5) << "axis " << i << " t " << t;
      EXPECT_NEAR((c.vel[i] - a.vel[i]) / (2 * h), b.acc[i], 2e-4) << "axis " << i << " t " << t;
      EXPECT_LT(std::abs(c.acc[i] - a.acc[i]), 0.01) << "acceleration jumps, axis " << i << " t " << t;
    }
  }
}

TEST(ReferenceTest, QuinticBlendEndpoints) {
  const Blend a = quintic_blend(0.0, 0.0, 8.0), m = quintic_blend(4.0, 0.0, 8.0),
              e = quintic_blend(8.0, 0.0, 8.0);
  EXPECT_EQ(a.s, 0.0);
  EXPECT_EQ(e.s, 1.0);
  EXPECT_NEAR(m.s, 0.5, 1e-15);
  EXPECT_NEAR(m.ds, 15.0 / 8.0 / 8.0, 1e-15);  // peak rate 15/(8T)
  EXPECT_NEAR(quintic_blend(8.0 - 1e-9, 0.0, 8.0).ds, 0.0, 1e-12);
}

TEST(ReferenceTest, PaperStepsReachTheirTargets) {
  const Reference r(ReferenceConfig{}, {0, 0, 0, 0});
  const ReferenceSample end = r.at(60.0);
  EXPECT_DOUBLE_EQ(end.pos[kRefX], 2.0);
  EXPECT_DOUBLE_EQ(end.pos[kRefY], 2.0);
  EXPECT_DOUBLE_EQ(end.pos[kRefZ], 2.0);
  EXPECT_DOUBLE_EQ(end.pos[kRefPsi], 0.3);
  EXPECT_EQ(r.at(9.99).pos[kRefX], 0.0);
  expect_c2(r, 45.0);
  ASSERT_TRUE(r.last_step(kRefY).has_value());
  EXPECT_EQ(r.last_step(kRefY)->t_start, 20.0);
}

TEST(ReferenceTest, EveryTypeIsTwiceDifferentiable) {
  for (ReferenceType type :
       {ReferenceType::hover, ReferenceType::helix, ReferenceType::figure8, ReferenceType::waypoints}) {
    ReferenceConfig c;
    c.type = type;
    const Reference r(c, {0.2, -0.1, 0.0, 0.0});
    expect_c2(r, 40.0);
    const ReferenceSample s0 = r.at(0.0);
    EXPECT_NEAR(s0.pos[kRefX], 0.2, 1e-12);  // starts where the vehicle is
    EXPECT_NEAR(s0.pos[kRefZ], 0.0, 1e-12);
    for (int i = 0; i < kRefAxes; ++i) EXPECT_NEAR(s0.vel[i], 0.0, 1e-12);
  }
}

TEST(ReferenceTest, SetpointBlendsFromTheCurrentReference) {
  ReferenceConfig c;
  c.type = ReferenceType::helix;
  Reference r(c, {0, 0, 0, 0});
  const ReferenceSample before = r.at(10.0);
  r.move_to(10.0, {1.0, 2.0, 3.0, 0.5}, 2.0);
  const ReferenceSample at = r.at(10.0);
  for (int i = 0; i < kRefAxes; ++i) {
    EXPECT_NEAR(at.pos[i], before.pos[i], 1e-12);
    EXPECT_NEAR(at.vel[i], before.vel[i], 1e-12);
  }
  const ReferenceSample end = r.at(12.5);
  EXPECT_DOUBLE_EQ(end.pos[kRefZ], 3.0);
  EXPECT_DOUBLE_EQ(end.vel[kRefX], 0.0);
}

}  // namespace
}  // namespace octosim::sim
