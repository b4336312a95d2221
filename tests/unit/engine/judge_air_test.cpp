// The judge with the truth of the air and the battery (sim/feasibility.hpp): the capacity it
// judges by is the plant's, with the coaxial interference's thrust factors and the thrust limit a
// sagging battery leaves.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "engine/run_report.hpp"
#include "engine_test_util.hpp"
#include "sim/coaxial_pair.hpp"

namespace octosim::engine {
namespace {

using nlohmann::json;
using testing::parse;

TEST(JudgeAirTest, TheInterferenceMakesAHoverTheIsolatedRotorsCouldHoldInfeasible) {
  // 4.2 kg (41.2 N): within the isolated rotors' 48 N, beyond the pairs' 4 · 6 (k_u + k_l) = 39.4 N.
  json doc{{"scenario", "hover"},
           {"controller", {{"type", "pid"}}},
           {"plant", {{"mass", 4.2}}},
           {"duration", 1.0}};
  const HeadlessResult isolated = run_headless(parse(doc), nullptr);
  ASSERT_TRUE(isolated.metrics.verdict);
  EXPECT_FALSE(isolated.metrics.verdict->infeasible_at);
  doc["plant"]["aero"] = {{"coaxial", {{"enabled", true}}}};
  const HeadlessResult pairs = run_headless(parse(doc), nullptr);
  ASSERT_TRUE(pairs.metrics.verdict);
  const sim::VerdictMetrics& v = *pairs.metrics.verdict;
  ASSERT_TRUE(v.infeasible_at);
  EXPECT_EQ(*v.infeasible_at, 0.0);
  const sim::PairFactors f = sim::pair_factors({1.0, 1.0}, sim::CoaxialPairParams{});
  EXPECT_NEAR(*v.capacity_at_infeasible, 4 * 6.0 * (f.thrust.upper + f.thrust.lower) / (4.2 * 9.81), 1e-12);
}

TEST(JudgeAirTest, ASaggingBatteryMakesTheHoverInfeasibleWhenItsLimitCannotHoldTheWeight) {
  // 2.5 kg on a nearly empty pack (as in power_test): the eight limits fall below 24.5 N.
  const HeadlessResult r =
      run_headless(parse(json{{"scenario", "hover"},
                              {"duration", 20.0},
                              {"plant", {{"mass", 2.5}}},
                              {"controller", {{"prior", {{"mass", 2.5}}}}},
                              {"battery", {{"enabled", true}, {"capacity", 0.05}, {"initial_soc", 0.2}}}}),
                   nullptr);
  double short_at = -1.0;
  for (const FlightEvent& e : r.events)
    if (e.kind == "battery" && e.detail.find("thrust capacity") == 0) short_at = e.t;
  ASSERT_GE(short_at, 0.0);
  ASSERT_TRUE(r.metrics.verdict);
  const sim::VerdictMetrics& v = *r.metrics.verdict;
  ASSERT_TRUE(v.infeasible_at) << "the judge never saw the sag";
  // The judge sees the sag from the limit in force: infeasible as the limit crosses what the hover
  // needs, no later than the battery event's coarser test (Σ λ F_max < m g) and not from the start.
  EXPECT_GT(*v.infeasible_at, 1.0);
  EXPECT_LE(*v.infeasible_at, short_at + 0.0011);
  EXPECT_GT(*v.capacity_at_infeasible, 0.99);
  EXPECT_LT(*v.capacity_at_infeasible, 1.0);
}

}  // namespace
}  // namespace octosim::engine
