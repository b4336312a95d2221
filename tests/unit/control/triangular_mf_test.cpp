#include "control/fuzzy/triangular_mf.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace octosim::control {
namespace {

constexpr double kTol = 1e-15;

TEST(TriangularMfTest, PlainTriangle) {
  const TriangularMf mf(-1.0, 0.0, 2.0);
  EXPECT_EQ(mf.membership(-5.0), 0.0);
  EXPECT_EQ(mf.membership(-1.0), 0.0);
  EXPECT_NEAR(mf.membership(-0.25), 0.75, kTol);
  EXPECT_EQ(mf.membership(0.0), 1.0);
  EXPECT_NEAR(mf.membership(0.5), 0.75, kTol);
  EXPECT_EQ(mf.membership(2.0), 0.0);
  EXPECT_EQ(mf.membership(9.0), 0.0);
}

TEST(TriangularMfTest, Shoulders) {
  const TriangularMf left(0.0, -1.0, 0.0, TriangularMf::Shoulder::left);
  EXPECT_EQ(left.membership(-100.0), 1.0);
  EXPECT_EQ(left.membership(-1.0), 1.0);
  EXPECT_NEAR(left.membership(-0.25), 0.25, kTol);
  EXPECT_EQ(left.membership(0.5), 0.0);
  const TriangularMf right(0.0, 1.0, 0.0, TriangularMf::Shoulder::right);
  EXPECT_EQ(right.membership(100.0), 1.0);
  EXPECT_NEAR(right.membership(0.25), 0.25, kTol);
  EXPECT_EQ(right.membership(-0.5), 0.0);
}

TEST(TriangularMfTest, RejectsUnorderedCorners) {
  EXPECT_THROW(TriangularMf(0.0, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(TriangularMf(0.0, 1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(TriangularMf(0.0, 1.0, 0.5, TriangularMf::Shoulder::left), std::invalid_argument);
  EXPECT_NO_THROW(TriangularMf(5.0, 1.0, 2.0, TriangularMf::Shoulder::left));
}

}  // namespace
}  // namespace octosim::control
