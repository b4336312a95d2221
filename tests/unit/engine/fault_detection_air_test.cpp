// Fault detection with the coaxial interference on and the allocator told the air's prior: the
// detector predicts through its model of the pairs (engine/simulation.cpp CoaxialAirModel), its
// λ̂ is the rotor's own effectiveness, and it reaches the allocator with the air's prior kept apart.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/simulation.hpp"
#include "engine_test_util.hpp"
#include "fdi_expectations.hpp"
#include "sim/coaxial_pair.hpp"

namespace octosim::engine {
namespace {

using nlohmann::json;
using testing::parse;

TEST(FaultDetectionAirTest, EachRotorLostUnderTheInterferenceIsIsolatedOnceAndTheAllocatorKeepsThePrior) {
  const sim::PairFactors air = sim::pair_factors({1.0, 1.0}, sim::CoaxialPairParams{});
  struct Case {
    int rotor;
    double effectiveness;
  };
  // Every rotor lost whole (which frees its partner from the wake or the suction: the partner's
  // thrust factor jumps to 1), and an upper and a lower rotor half lost.
  std::vector<Case> cases;
  for (int rotor = 1; rotor <= sim::kRotors; ++rotor) cases.push_back({rotor, 0.0});
  cases.push_back({1, 0.5});
  cases.push_back({4, 0.5});
  for (const Case& k : cases) {
    const int rotor = k.rotor;
    const std::string what = "rotor " + std::to_string(rotor) + ", λ " + std::to_string(k.effectiveness);
    const config::RunConfig c =
        parse(json{{"scenario", "sensor_fusion"},
                   {"duration", 15.0},
                   {"plant", {{"aero", {{"coaxial", {{"enabled", true}, {"allocator_prior", true}}}}}}},
                   {"faults",
                    {{{"t", 9.0},
                      {"rotor", rotor},
                      {"effectiveness", k.effectiveness},
                      {"known_to_allocator", false}}}}});
    Simulation s(c);
    s.advance(s.total_steps(), nullptr);
    ASSERT_EQ(s.outcome().status, RunStatus::completed) << what << ": " << s.outcome().reason;
    const sim::Metrics m = s.metrics();
    ASSERT_TRUE(m.fdi) << what;
    testing::expect_isolated_once(*m.fdi, rotor, what);
    if (HasFatalFailure()) return;
    ASSERT_TRUE(m.fdi->lambda_hat) << what;
    EXPECT_NEAR(*m.fdi->lambda_hat, k.effectiveness, 0.05) << what;
    const sim::ThrustAllocator& a = s.allocator();
    for (int j = 0; j < sim::kRotors; ++j) {
      const double prior = sim::is_upper_rotor(j) ? air.thrust.upper : air.thrust.lower;
      EXPECT_DOUBLE_EQ(a.effectiveness_prior()[j], prior) << what << ", rotor " << j + 1;
      if (j == rotor - 1) continue;
      EXPECT_EQ(a.known_effectiveness()[j], 1.0) << what << ", rotor " << j + 1;
    }
    // The detector's λ̂ is the rotor's own; the allocator's belief is the air's prior times it,
    // and the column of A carries that belief.
    EXPECT_EQ(a.known_effectiveness()[rotor - 1], *m.fdi->lambda_hat) << what;
    EXPECT_NEAR(a.believed_effectiveness()[rotor - 1],
                a.effectiveness_prior()[rotor - 1] * a.known_effectiveness()[rotor - 1], 1e-15)
        << what;
    EXPECT_LT((a.effectiveness().col(rotor - 1) -
               a.nominal_effectiveness().col(rotor - 1) * a.believed_effectiveness()[rotor - 1])
                  .cwiseAbs()
                  .maxCoeff(),
              1e-15)
        << what;
  }
}

TEST(FaultDetectionAirTest, AHealthyFlightUnderTheInterferenceRaisesNoAlarm) {
  const config::RunConfig c =
      parse(json{{"scenario", "sensor_fusion"},
                 {"plant", {{"aero", {{"coaxial", {{"enabled", true}, {"allocator_prior", true}}}}}}},
                 {"faults", json::array()}});
  Simulation s(c);
  s.advance(s.total_steps(), nullptr);
  ASSERT_EQ(s.outcome().status, RunStatus::completed) << s.outcome().reason;
  const sim::Metrics m = s.metrics();
  ASSERT_TRUE(m.fdi);
  EXPECT_EQ(m.fdi->detections, 0);
}

}  // namespace
}  // namespace octosim::engine
