#include "control/fuzzy/type_reducer.hpp"

#include <gtest/gtest.h>

#include "control/fuzzy/fixed_point_reducer.hpp"
#include "control/fuzzy/karnik_mendel_reducer.hpp"
#include "control/fuzzy/scan_reducer.hpp"

namespace octosim::control {
namespace {

TEST(TypeReducerTest, FactoryBuildsTheNamedMethod) {
  EXPECT_NE(dynamic_cast<FixedPointReducer*>(make_type_reducer(TypeReduction::fast).get()), nullptr);
  EXPECT_NE(dynamic_cast<KarnikMendelReducer*>(make_type_reducer(TypeReduction::km).get()), nullptr);
}

}  // namespace
}  // namespace octosim::control
