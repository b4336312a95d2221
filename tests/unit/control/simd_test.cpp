#include "control/fuzzy/simd.hpp"

#include <gtest/gtest.h>

namespace octosim::control::simd {
namespace {

TEST(SimdWidthChoiceTest, KnownValuesAndUnsetAreAccepted) {
  EXPECT_FALSE(width_choice_error(nullptr));
  EXPECT_FALSE(width_choice_error(""));
  EXPECT_FALSE(width_choice_error("best"));
  EXPECT_FALSE(width_choice_error("portable"));
}

TEST(SimdWidthChoiceTest, AnUnknownValueNamesTheVariableAndTheValuesAllowed) {
  for (const char* bad : {"bogus", "Portable", "avx2", "portable "}) {
    const auto e = width_choice_error(bad);
    ASSERT_TRUE(e) << bad;
    EXPECT_NE(e->find("OCTOSIM_SIMD"), std::string::npos) << *e;
    EXPECT_NE(e->find("best or portable"), std::string::npos) << *e;
    EXPECT_NE(e->find(std::string("\"") + bad + "\""), std::string::npos) << *e;
  }
}

}  // namespace
}  // namespace octosim::control::simd
