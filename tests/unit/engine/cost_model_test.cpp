#include "engine/cost_model.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <stdexcept>

#include "unit/engine/engine_test_util.hpp"

namespace octosim::engine {
namespace {

using nlohmann::json;
using testing::parse;

TEST(CostModelTest, TheKindNamesWhatDrivesTheCost) {
  EXPECT_EQ(cost_kind(parse(json{{"scenario", "paper"}})), "it2_adaptive/none/ideal @ 0.001 s");
  EXPECT_EQ(cost_kind(parse(json{{"scenario", "hover"},
                                 {"controller", {{"type", "pid"}}},
                                 {"dt_control", 0.002},
                                 {"dt_plant", 0.001}})),
            "pid/none/ideal @ 0.002 s");
  EXPECT_NE(cost_kind(parse(json{{"scenario", "paper"}, {"pace", 1}})),
            cost_kind(parse(json{{"scenario", "paper"}, {"controller", {{"type", "smc"}}}})));
}

TEST(CostModelTest, BeforeAMeasurementThePriorScaledByTheControlRate) {
  CostModel m(0.005);
  EXPECT_DOUBLE_EQ(m.cost("k", 0.001), 0.005);
  EXPECT_DOUBLE_EQ(m.cost("k", 0.002), 0.0025);  // half the control steps per simulated second
  EXPECT_TRUE(m.learned().empty());
}

TEST(CostModelTest, LearningConvergesToTheMeasuredCostFromAnyStart) {
  CostModel m(0.005);
  m.observe("paper", 0.23, 120.0);  // the first measurement is taken as it is
  EXPECT_DOUBLE_EQ(m.cost("paper", 0.001), 0.23 / 120.0);
  for (int i = 0; i < 40; ++i) m.observe("paper", 0.5, 100.0);  // the kind got dearer
  EXPECT_NEAR(m.cost("paper", 0.001), 0.005, 1e-7);
  EXPECT_EQ(m.learned().at("paper").samples, 41);
  // One noisy measurement moves it by kAlpha of the difference only.
  m.observe("paper", 1.0, 100.0);
  EXPECT_NEAR(m.cost("paper", 0.001), 0.005 + CostModel::kAlpha * (0.01 - 0.005), 1e-7);
  EXPECT_DOUBLE_EQ(m.cost("other", 0.001), 0.005);  // other kinds keep the prior
}

TEST(CostModelTest, TooShortOrNonsenseMeasurementsAreIgnored) {
  CostModel m(0.005);
  m.observe("k", 0.01, 0.5);  // under kMinSimSeconds
  m.observe("k", -1.0, 10.0);
  m.observe("k", 0.0, 10.0);
  m.observe("k", std::numeric_limits<double>::quiet_NaN(), 10.0);
  EXPECT_TRUE(m.learned().empty());
  EXPECT_THROW(CostModel(0.0), std::invalid_argument);
}

TEST(CostModelTest, APacedRunClaimsPaceTimesItsCostAtMostOneWorker) {
  EXPECT_DOUBLE_EQ(paced_cost(1.0, 0.002), 0.002);
  EXPECT_DOUBLE_EQ(paced_cost(4.0, 0.002), 0.008);
  EXPECT_DOUBLE_EQ(paced_cost(1000.0, 0.002), 1.0);
  EXPECT_DOUBLE_EQ(paced_cost(0.0, 0.002), 1.0);  // re-paced to as fast as it can
}

}  // namespace
}  // namespace octosim::engine
