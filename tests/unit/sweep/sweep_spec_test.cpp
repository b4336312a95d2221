#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "sweep/counter_rng.hpp"
#include "sweep/sweep_plan.hpp"

namespace octosim::sweep {
namespace {

using nlohmann::json;

json minimal() {
  return json{{"base", {{"scenario", "hover"}, {"duration", 1.0}}}, {"controllers", {"pid"}}};
}

SweepPlan plan_of(const json& doc, bool validate = true) {
  SweepLimits limits;
  limits.validate_cases = validate;
  PlanResult r = load_sweep(doc, limits);
  if (!r.ok()) {
    std::string all;
    for (const auto& e : r.errors) all += e.message() + " | ";
    ADD_FAILURE() << all;
    throw std::runtime_error("bad spec in test: " + all);
  }
  return std::move(*r.plan);
}

/// The first error a spec gets, as pointer and detail.
FieldError first_error(const json& doc, const SweepLimits& limits = {}) {
  PlanResult r = load_sweep(doc, limits);
  EXPECT_FALSE(r.ok());
  if (r.errors.empty()) return {"<none>", "<none>"};
  return r.errors.front();
}

TEST(SweepSpecTest, MinimalSpecGetsTheDocumentedDefaults) {
  const SweepPlan p = plan_of(minimal());
  EXPECT_EQ(p.n_cases(), 1);
  EXPECT_EQ(p.n_flights(), 1);
  EXPECT_EQ(p.spec().metrics, default_metrics());
  EXPECT_EQ(p.spec().telemetry.keep, TelemetryKeep::none);
  EXPECT_EQ(p.spec().max_cases, kDefaultMaxCases);
  EXPECT_EQ(p.spec().success.max_abs_error[sim::kMx], 0.1);
  EXPECT_EQ(p.spec().success.max_abs_error[sim::kMz], 0.1);
  EXPECT_FALSE(p.spec().success.max_abs_error[sim::kMpsi].has_value());
  EXPECT_EQ(p.controller_label(0), "pid");
}

TEST(SweepSpecTest, CasesAreTheGridProductTimesTheDraws) {
  json doc = minimal();
  doc["controllers"] = {"pid", "smc"};
  doc["grid"] = {{"/plant/mass", {1.2, 1.6, 2.0}}, {"/plant/Ix", {0.03, 0.05}}};
  doc["random"] = {
      {"n", 4}, {"seed", 3}, {"draws", {{"/plant/Iy", {{"dist", "uniform"}, {"min", 0.03}, {"max", 0.05}}}}}};
  const SweepPlan p = plan_of(doc);
  EXPECT_EQ(p.grid_size(), 6);
  EXPECT_EQ(p.random_size(), 4);
  EXPECT_EQ(p.n_cases(), 24);
  EXPECT_EQ(p.n_flights(), 48);
  doc["random"]["n"] = 0;
  doc["random"].erase("draws");
  EXPECT_EQ(plan_of(doc).n_cases(), 6);
  doc.erase("random");
  doc.erase("grid");
  EXPECT_EQ(plan_of(doc).n_cases(), 1);
}

TEST(SweepSpecTest, CaseIndexIsGridCombinationThenDraw) {
  json doc = minimal();
  // Sorted: "/plant/Ix" before "/plant/mass", the last varying fastest.
  doc["grid"] = {{"/plant/mass", {1.2, 1.6, 2.0}}, {"/plant/Ix", {0.03, 0.05}}};
  doc["random"] = {{"n", 2}, {"seed", 1}};
  const SweepPlan p = plan_of(doc);
  EXPECT_EQ(p.param_pointers(), (std::vector<std::string>{"/plant/Ix", "/plant/mass"}));
  // k = g · R + r; g = i_Ix · 3 + i_mass.
  EXPECT_EQ(p.params(0), (json{{"/plant/Ix", 0.03}, {"/plant/mass", 1.2}}));
  EXPECT_EQ(p.params(1), (json{{"/plant/Ix", 0.03}, {"/plant/mass", 1.2}}));  // r = 1
  EXPECT_EQ(p.params(2), (json{{"/plant/Ix", 0.03}, {"/plant/mass", 1.6}}));
  EXPECT_EQ(p.params(7), (json{{"/plant/Ix", 0.05}, {"/plant/mass", 1.2}}));
  EXPECT_EQ(p.params(11), (json{{"/plant/Ix", 0.05}, {"/plant/mass", 2.0}}));
  // Seeds: one per draw r, the same at every grid point and for every controller.
  EXPECT_EQ(p.flight_seed(0), p.flight_seed(2));
  EXPECT_NE(p.flight_seed(0), p.flight_seed(1));
  EXPECT_LT(p.flight_seed(1), 1ull << 53);
  const config::ParseResult c = p.flight_config(7, 0);
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c.config->plant.Ix, 0.05);
  EXPECT_EQ(c.config->plant.mass, 1.2);
  EXPECT_EQ(c.config->seed, p.flight_seed(7));
}

json draw_spec(json dist, std::int64_t n = 64, std::uint64_t seed = 11) {
  json doc = minimal();
  doc["random"] = {{"n", n}, {"seed", seed}, {"draws", {{"/plant/mass", std::move(dist)}}}};
  return doc;
}

TEST(SweepSpecTest, DrawsDependOnlyOnSeedCaseAndPointer) {
  const json uniform = {{"dist", "uniform"}, {"min", 1.0}, {"max", 2.0}};
  const SweepPlan a = plan_of(draw_spec(uniform));
  // Another plan: more draws, another pointer added, a grid, two controllers, read backwards.
  json other = draw_spec(uniform, 200);
  other["random"]["draws"]["/plant/Ix"] = {{"dist", "normal"}, {"mean", 0.04}, {"sd", 0.001}};
  other["grid"] = {{"/duration", {1.0, 0.5}}};
  other["controllers"] = {"smc", "pid"};
  const SweepPlan b = plan_of(other);
  std::vector<double> forward, backward;
  for (std::int64_t k = 0; k < 64; ++k) forward.push_back(a.params(k)["/plant/mass"].get<double>());
  for (std::int64_t k = 63; k >= 0; --k) backward.push_back(b.params(k)["/plant/mass"].get<double>());
  std::reverse(backward.begin(), backward.end());
  EXPECT_EQ(forward, backward);
  // Common random numbers: grid point 1 (k + 200) sees draw r again.
  EXPECT_EQ(b.params(5)["/plant/mass"], b.params(205)["/plant/mass"]);
  EXPECT_EQ(b.params(5)["/duration"], 1.0);
  EXPECT_EQ(b.params(205)["/duration"], 0.5);
  // Another seed, other values.
  const SweepPlan c = plan_of(draw_spec(uniform, 64, 12));
  EXPECT_NE(c.params(0)["/plant/mass"], a.params(0)["/plant/mass"]);
  // The generator itself is a pure function of its coordinates.
  EXPECT_EQ(counter_uniform(1, 2, 3, 4), counter_uniform(1, 2, 3, 4));
  EXPECT_NE(counter_uniform(1, 2, 3, 4), counter_uniform(1, 2, 3, 5));
  EXPECT_NE(counter_uniform(1, 2, 3, 4), counter_uniform(1, 3, 3, 4));
}

std::vector<json> draws_of(const json& dist, std::int64_t n) {
  const SweepPlan p = plan_of(draw_spec(dist, n), false);
  std::vector<json> out;
  for (std::int64_t k = 0; k < n; ++k) out.push_back(p.params(k)["/plant/mass"]);
  return out;
}

void mean_var(const std::vector<json>& v, double& mean, double& var) {
  double s = 0, ss = 0;
  for (const auto& x : v) s += x.get<double>();
  mean = s / static_cast<double>(v.size());
  for (const auto& x : v) ss += (x.get<double>() - mean) * (x.get<double>() - mean);
  var = ss / static_cast<double>(v.size() - 1);
}

constexpr std::int64_t kN = 10000;

TEST(SweepSpecTest, UniformDrawsHaveTheirMeanAndVariance) {
  const auto v = draws_of({{"dist", "uniform"}, {"min", 2.0}, {"max", 5.0}}, kN);
  double mean = 0, var = 0;
  mean_var(v, mean, var);
  // mean 3.5, variance 9/12 = 0.75; 4 standard errors: 4·√(0.75/n) = 0.035, 4·0.0095 for the variance.
  EXPECT_NEAR(mean, 3.5, 0.035);
  EXPECT_NEAR(var, 0.75, 0.04);
  for (const auto& x : v) {
    EXPECT_GE(x.get<double>(), 2.0);
    EXPECT_LE(x.get<double>(), 5.0);
  }
}

TEST(SweepSpecTest, NormalDrawsHaveTheirMeanAndVariance) {
  const auto v = draws_of({{"dist", "normal"}, {"mean", 1.5}, {"sd", 0.2}}, kN);
  double mean = 0, var = 0;
  mean_var(v, mean, var);
  EXPECT_NEAR(mean, 1.5, 4 * 0.2 / 100.0);                 // 4 standard errors of the mean
  EXPECT_NEAR(var, 0.04, 4 * 0.04 * std::sqrt(2.0 / kN));  // of the variance: σ² √(2/n)
  // Truncated: resampled into [1.4, 1.7]; a value inside the bounds is the untruncated one.
  const auto t = draws_of({{"dist", "normal"}, {"mean", 1.5}, {"sd", 0.2}, {"min", 1.4}, {"max", 1.7}}, 2000);
  int same = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_GE(t[i].get<double>(), 1.4);
    EXPECT_LE(t[i].get<double>(), 1.7);
    same += t[i] == v[i];
  }
  // P(1.4 <= X <= 1.7) = Φ(1) − Φ(−0.5) = 0.533: that share keeps its first draw.
  EXPECT_NEAR(same / 2000.0, 0.533, 0.05);
}

TEST(SweepSpecTest, LoguniformIsUniformInTheLogarithm) {
  const auto v = draws_of({{"dist", "loguniform"}, {"min", 1.0}, {"max", 100.0}}, kN);
  double s = 0;
  for (const auto& x : v) {
    EXPECT_GE(x.get<double>(), 1.0);
    EXPECT_LE(x.get<double>(), 100.0);
    s += std::log10(x.get<double>());
  }
  EXPECT_NEAR(s / kN, 1.0, 4 * (2.0 / std::sqrt(12.0)) / 100.0);
}

TEST(SweepSpecTest, IntegerBoundsAreInclusiveAndChoiceCoversEveryValue) {
  json doc = minimal();
  doc["random"] = {{"n", kN},
                   {"seed", 5},
                   {"draws",
                    {{"/faults/0/rotor", {{"dist", "integer"}, {"min", 1}, {"max", 8}}},
                     {"/reference/type", {{"dist", "choice"}, {"values", {"hover", "helix", "figure8"}}}}}}};
  SweepLimits limits;
  limits.validate_cases = false;
  const SweepPlan p = *load_sweep(doc, limits).plan;
  std::map<std::int64_t, int> rotors;
  std::map<std::string, int> types;
  for (std::int64_t k = 0; k < kN; ++k) {
    const json params = p.params(k);
    ASSERT_TRUE(params["/faults/0/rotor"].is_number_integer());
    ++rotors[params["/faults/0/rotor"].get<std::int64_t>()];
    ++types[params["/reference/type"].get<std::string>()];
  }
  ASSERT_EQ(rotors.size(), 8u);
  EXPECT_EQ(rotors.begin()->first, 1);
  EXPECT_EQ(rotors.rbegin()->first, 8);
  for (const auto& [r, n] : rotors) EXPECT_NEAR(n, kN / 8.0, 4 * std::sqrt(kN / 8.0)) << r;
  ASSERT_EQ(types.size(), 3u);
  for (const auto& [t, n] : types) EXPECT_NEAR(n, kN / 3.0, 4 * std::sqrt(kN / 3.0)) << t;
}

TEST(SweepSpecTest, ControllersArePairedOnTheSameCase) {
  json doc = draw_spec({{"dist", "uniform"}, {"min", 1.0}, {"max", 2.0}}, 3);
  doc["controllers"] = json::array(
      {"it2_adaptive", json{{"type", "smc"}, {"smc", {{"x", {{"c", 3}}}}}}, json{{"x", {{"c", 12}}}}});
  const SweepPlan p = plan_of(doc);
  EXPECT_EQ(p.controller_label(0), "it2_adaptive#0");
  EXPECT_EQ(p.controller_label(1), "smc");
  EXPECT_EQ(p.controller_label(2), "it2_adaptive#2");  // an object without type: base's (hover: it2)
  const auto a = p.flight_config(2, 0), b = p.flight_config(2, 1), c = p.flight_config(2, 2);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  EXPECT_EQ(a.config->plant.mass, b.config->plant.mass);
  EXPECT_EQ(a.config->seed, b.config->seed);
  EXPECT_EQ(b.config->controller.type, control::ControllerType::smc);
  EXPECT_EQ(b.config->controller.smc.axes[0].c, 3.0);
  EXPECT_EQ(c.config->controller.adaptive.axes[0].c, 12.0);
  EXPECT_EQ(c.config->controller.adaptive.axes[1].c, a.config->controller.adaptive.axes[1].c);
}

TEST(SweepSpecTest, APointerThroughAListEditsTheScenariosList) {
  json doc = minimal();
  doc["base"] = {{"scenario", "rotor_failure"}, {"duration", 1.0}};
  doc["grid"] = {{"/faults/0/t", {10.0, 20.0}}};
  const SweepPlan p = plan_of(doc);
  const auto c = p.flight_config(1, 0);
  ASSERT_TRUE(c.ok());
  ASSERT_EQ(c.config->faults.size(), 1u);
  EXPECT_EQ(c.config->faults[0].t, 20.0);
  EXPECT_EQ(c.config->faults[0].rotor, 3);  // the preset's, kept
  EXPECT_TRUE(c.config->faults[0].known_to_allocator);
}

TEST(SweepSpecTest, TelemetryEverySetsRecordEvery) {
  json doc = minimal();
  doc["telemetry"] = {{"every", 7}};
  const auto c = plan_of(doc).flight_config(0, 0);
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c.config->record_every, 7);
  doc["telemetry"] = "failures";
  EXPECT_EQ(plan_of(doc).spec().telemetry.keep, TelemetryKeep::failures);
}

TEST(SweepSpecTest, NormalisedSpecReadsBackWithTheSameHash) {
  json doc = draw_spec({{"dist", "normal"}, {"mean", 1.5}, {"sd", 0.1}, {"min", 1.3}}, 5);
  doc["grid"] = {{"/plant/Ix", {0.03, 0.04}}};
  doc["random"]["draws"]["/faults/0/rotor"] = {{"dist", "integer"}, {"min", 1}, {"max", 8}};
  doc["base"]["faults"] = json::array({json{{"t", 0.5}, {"rotor", 2}}});
  const SweepPlan p = plan_of(doc);
  const json once = to_json(p.spec());
  const SweepPlan q = plan_of(once);
  EXPECT_EQ(to_json(q.spec()), once);
  EXPECT_EQ(p.hash(), q.hash());
  EXPECT_EQ(p.hash().size(), 16u);
  doc["random"]["seed"] = 12;
  EXPECT_NE(plan_of(doc).hash(), p.hash());
}

// --- Bad input: each names its place in the spec ------------------------------------------------

TEST(SweepSpecTest, SameMovesAFieldWithAGridAxisOrADraw) {
  json doc = minimal();
  doc["grid"] = {{"/controller/pid/x/kp", {1.0, 2.0, 3.0}}};
  doc["random"] = {
      {"n", 4}, {"seed", 3}, {"draws", {{"/plant/Ix", {{"dist", "uniform"}, {"min", 0.03}, {"max", 0.06}}}}}};
  doc["same"] = {{"/controller/pid/y/kp", "/controller/pid/x/kp"}, {"/plant/Iy", "/plant/Ix"}};
  const SweepPlan plan = plan_of(doc);
  EXPECT_EQ(plan.n_cases(), 12);  // one axis of 3, not two: y's gain is not crossed with x's
  EXPECT_EQ(plan.param_pointers(), (std::vector<std::string>{"/controller/pid/x/kp", "/plant/Ix"}));
  for (std::int64_t k = 0; k < plan.n_cases(); ++k) {
    json d;
    ASSERT_FALSE(plan.flight_document(k, 0, d).has_value());
    EXPECT_EQ(d["controller"]["pid"]["y"]["kp"], d["controller"]["pid"]["x"]["kp"]) << k;
    EXPECT_EQ(d["plant"]["Iy"], d["plant"]["Ix"]) << k;
    EXPECT_EQ(d["plant"]["Ix"], plan.params(k)["/plant/Ix"]) << k;
  }
  // It is part of the spec (and its hash), and reads back as it was.
  const json norm = to_json(plan.spec());
  EXPECT_EQ(norm["same"]["/plant/Iy"], "/plant/Ix");
  EXPECT_EQ(spec_hash(parse_sweep_spec(norm).spec.value()), plan.hash());
  json without = doc;
  without.erase("same");
  EXPECT_NE(plan_of(without).hash(), plan.hash());
  EXPECT_FALSE(to_json(plan_of(without).spec()).contains("same"));  // older specs keep their hash
}

TEST(SweepSpecBadInputTest, SameNeedsAGridOrDrawSourceAndAFieldOfItsOwn) {
  json doc = minimal();
  doc["grid"] = {{"/plant/mass", {1.4, 1.8}}};
  doc["same"] = {{"/plant/Iy", "/plant/Ix"}};
  FieldError e = first_error(doc);
  EXPECT_EQ(e.pointer, "/same/~1plant~1Iy");
  EXPECT_NE(e.detail.find("grid or of the draws"), std::string::npos) << e.detail;
  doc["same"] = {{"/plant/mass", "/plant/mass"}};
  e = first_error(doc);
  EXPECT_EQ(e.pointer, "/same/~1plant~1mass");
  EXPECT_NE(e.detail.find("overlaps"), std::string::npos) << e.detail;
  doc["same"] = {{"/plant/Iy", 3}};
  EXPECT_EQ(first_error(doc).pointer, "/same/~1plant~1Iy");
  // A value the target field rejects names the same entry.
  doc["grid"] = {{"/plant/Ix", {0.04, 2e9}}};
  doc["same"] = {{"/plant/nope", "/plant/Ix"}};
  EXPECT_EQ(first_error(doc).pointer, "/same/~1plant~1nope");
}

TEST(SweepSpecBadInputTest, UnknownPointer) {
  json doc = minimal();
  doc["grid"] = {{"/plant/mas", json::array({1.0})}};
  FieldError e = first_error(doc);
  EXPECT_EQ(e.pointer, "/grid/~1plant~1mas");
  EXPECT_EQ(e.detail, "case 0, controller 0 (pid): /plant/mas: unknown field");
  doc.erase("grid");
  doc["random"] = {{"n", 2}, {"draws", {{"/plant/mas", {{"dist", "uniform"}, {"min", 1}, {"max", 2}}}}}};
  EXPECT_EQ(first_error(doc).pointer, "/random/draws/~1plant~1mas");
  doc["random"]["draws"] = {{"/bogus", {{"dist", "uniform"}, {"min", 1}, {"max", 2}}}};
  EXPECT_EQ(first_error(doc).pointer, "/random/draws/~1bogus");
}

TEST(SweepSpecBadInputTest, AValueTheFieldRejectsNamesTheCaseAndTheValue) {
  json doc = minimal();
  doc["grid"] = {{"/plant/mass", {1.2, 1.6, -1}}};
  doc["controllers"] = {"pid", "smc"};
  PlanResult r = load_sweep(doc);
  ASSERT_EQ(r.errors.size(), 1u);  // once, not once per case and controller
  EXPECT_EQ(r.errors[0].pointer, "/grid/~1plant~1mass/2");
  EXPECT_EQ(r.errors[0].detail,
            "case 2, controller 0 (pid): /plant/mass: must be in (0, 1000] kg, got -1 kg");
  // Through a draw: the draw's pointer.
  doc.erase("grid");
  doc["random"] = {{"n", 3}, {"draws", {{"/plant/mass", {{"dist", "uniform"}, {"min", -2}, {"max", -1}}}}}};
  const FieldError d = first_error(doc);
  EXPECT_EQ(d.pointer, "/random/draws/~1plant~1mass");
  EXPECT_NE(d.detail.find("case 0, controller 0 (pid): /plant/mass: must be in (0, 1000] kg, got -1."),
            std::string::npos)
      << d.detail;
  // A value of the wrong type.
  doc.erase("random");
  doc["grid"] = {{"/faults/0/rotor", {1, 2.5}}};
  doc["base"]["faults"] = json::array({json{{"t", 0.5}, {"rotor", 2}}});
  EXPECT_EQ(first_error(doc).pointer, "/grid/~1faults~10~1rotor/1");
}

TEST(SweepSpecBadInputTest, MinAboveMax) {
  json doc = draw_spec({{"dist", "uniform"}, {"min", 3}, {"max", 2}});
  FieldError e = first_error(doc);
  EXPECT_EQ(e.pointer, "/random/draws/~1plant~1mass/min");
  EXPECT_EQ(e.detail, "must be <= max (2), got 3");
  EXPECT_EQ(first_error(draw_spec({{"dist", "integer"}, {"min", 9}, {"max", 8}})).pointer,
            "/random/draws/~1plant~1mass/min");
  EXPECT_EQ(
      first_error(draw_spec({{"dist", "normal"}, {"mean", 1}, {"sd", 1}, {"min", 2}, {"max", 1}})).pointer,
      "/random/draws/~1plant~1mass/min");
  EXPECT_EQ(first_error(draw_spec({{"dist", "loguniform"}, {"min", 0}, {"max", 1}})).pointer,
            "/random/draws/~1plant~1mass/min");
  EXPECT_EQ(first_error(draw_spec({{"dist", "integer"}, {"min", 1.5}, {"max", 8}})).pointer,
            "/random/draws/~1plant~1mass/min");
  // Bounds that keep almost nothing of the normal.
  EXPECT_EQ(first_error(draw_spec({{"dist", "normal"}, {"mean", 0}, {"sd", 1}, {"min", 5}})).pointer,
            "/random/draws/~1plant~1mass/min");
  EXPECT_EQ(first_error(draw_spec({{"dist", "normal"}, {"mean", 1}, {"sd", -1}})).pointer,
            "/random/draws/~1plant~1mass/sd");
  EXPECT_EQ(first_error(draw_spec({{"dist", "gaussian"}})).pointer, "/random/draws/~1plant~1mass/dist");
  EXPECT_EQ(first_error(draw_spec({{"dist", "uniform"}, {"min", 1}})).pointer,
            "/random/draws/~1plant~1mass/max");
  EXPECT_EQ(first_error(draw_spec({{"dist", "uniform"}, {"min", 1}, {"max", 2}, {"sd", 1}})).pointer,
            "/random/draws/~1plant~1mass/sd");
  EXPECT_EQ(first_error(draw_spec({{"dist", "choice"}, {"values", json::array()}})).pointer,
            "/random/draws/~1plant~1mass/values");
}

TEST(SweepSpecBadInputTest, EmptyGridAndNegativeN) {
  json doc = minimal();
  doc["grid"] = {{"/plant/mass", json::array()}};
  EXPECT_EQ(first_error(doc).pointer, "/grid/~1plant~1mass");
  doc["grid"] = {{"/plant/mass", 1.5}};
  EXPECT_EQ(first_error(doc).pointer, "/grid/~1plant~1mass");
  doc.erase("grid");
  doc["random"] = {{"n", -1}};
  FieldError e = first_error(doc);
  EXPECT_EQ(e.pointer, "/random/n");
  EXPECT_EQ(e.detail, "must be >= 0, got -1");
  doc["random"] = {{"n", 0}, {"draws", {{"/plant/mass", {{"dist", "uniform"}, {"min", 1}, {"max", 2}}}}}};
  EXPECT_EQ(first_error(doc).pointer, "/random/n");
  doc["random"] = {{"seed", 1}};
  EXPECT_EQ(first_error(doc).pointer, "/random/n");
}

TEST(SweepSpecBadInputTest, MoreCasesThanTheCap) {
  json doc = minimal();
  doc["grid"] = {{"/plant/mass", {1.0, 1.1, 1.2, 1.3}}, {"/plant/Ix", {0.03, 0.04, 0.05}}};
  doc["max_cases"] = 10;
  FieldError e = first_error(doc);
  EXPECT_EQ(e.pointer, "/grid");
  EXPECT_EQ(e.detail, "the sweep has 12 cases (grid 12 x random 1), more than max_cases (10)");
  doc["random"] = {{"n", 2}};
  doc["max_cases"] = 20;
  EXPECT_EQ(first_error(doc).pointer, "/random/n");
  // max_cases itself above the hard cap.
  SweepLimits limits;
  limits.hard_max_cases = 5;
  doc["max_cases"] = 10;
  e = first_error(doc, limits);
  EXPECT_EQ(e.pointer, "/max_cases");
  EXPECT_EQ(e.detail, "must be in [1, 5] (the hard cap), got 10");
  doc.erase("max_cases");  // the default is the hard cap when that is lower
  EXPECT_EQ(first_error(doc, limits).pointer, "/random/n");
}

TEST(SweepSpecBadInputTest, StructureErrors) {
  EXPECT_EQ(first_error(json::array()).pointer, "");
  json doc = minimal();
  doc["bogus"] = 1;
  EXPECT_EQ(first_error(doc).pointer, "/bogus");
  doc = minimal();
  doc.erase("base");
  EXPECT_EQ(first_error(doc).pointer, "/base");
  doc = minimal();
  doc["base"].erase("scenario");
  EXPECT_EQ(first_error(doc).pointer, "/base/scenario");
  doc = minimal();
  doc["controllers"] = json::array();
  EXPECT_EQ(first_error(doc).pointer, "/controllers");
  doc["controllers"] = {"pid", 3};
  EXPECT_EQ(first_error(doc).pointer, "/controllers/1");
  doc = minimal();
  doc["grid"] = {{"plant/mass", json::array({1})}};
  EXPECT_EQ(first_error(doc).pointer, "/grid/plant~1mass");
  doc["grid"] = {{"/plant/mass", json::array({1})}, {"/plant", json::array({json::object()})}};
  EXPECT_EQ(first_error(doc).pointer, "/grid/~1plant~1mass");  // overlaps /grid/~1plant
  doc = minimal();
  doc["metrics"] = {"rmse/x", "rmse/q"};
  EXPECT_EQ(first_error(doc).pointer, "/metrics/1");
  doc["metrics"] = {"rmse/x", "rmse/x"};
  EXPECT_EQ(first_error(doc).pointer, "/metrics/1");
  doc = minimal();
  doc["success"] = {{"max_abs_error", {{"w", 0.1}}}};
  EXPECT_EQ(first_error(doc).pointer, "/success/max_abs_error/w");
  doc = minimal();
  doc["telemetry"] = {{"every", 0}};
  EXPECT_EQ(first_error(doc).pointer, "/telemetry/every");
  doc["telemetry"] = "all";
  EXPECT_EQ(first_error(doc).pointer, "/telemetry");
}

TEST(SweepSpecBadInputTest, ErrorsInBaseAndControllersPointThere) {
  json doc = minimal();
  doc["base"]["plant"] = {{"mass", -1}};
  FieldError e = first_error(doc);
  EXPECT_EQ(e.pointer, "/base/plant/mass");
  EXPECT_EQ(e.detail, "controller 0: /plant/mass: must be in (0, 1000] kg, got -1 kg");
  doc = minimal();
  doc["controllers"] = {"pid", "pdi"};
  EXPECT_EQ(first_error(doc).pointer, "/controllers/1");
  doc["controllers"] = json::array({json{{"type", "pid"}, {"pid", {{"x", {{"kp", -1}}}}}}});
  EXPECT_EQ(first_error(doc).pointer, "/controllers/0/pid/x/kp");
  doc["base"]["scenario"] = "nowhere";
  EXPECT_EQ(first_error(doc).pointer, "/base/scenario");
}

TEST(SweepSpecBadInputTest, APointerThroughAMissingListItem) {
  json doc = minimal();  // hover has no faults
  doc["grid"] = {{"/faults/0/t", json::array({1.0})}};
  FieldError e = first_error(doc);
  EXPECT_EQ(e.pointer, "/grid/~1faults~10~1t");
  EXPECT_NE(e.detail.find("/faults: has 0 items"), std::string::npos) << e.detail;
  doc["grid"] = {{"/duration/x", json::array({1.0})}};
  EXPECT_EQ(first_error(doc).pointer, "/grid/~1duration~1x");
}

TEST(SweepSpecBadInputTest, ACrossFieldErrorOfOneCase) {
  json doc = minimal();
  doc["grid"] = {{"/dt_control", {0.001, 0.0015}}};
  FieldError e = first_error(doc);
  EXPECT_EQ(e.pointer, "/grid/~1dt_control/1");
  EXPECT_NE(e.detail.find("case 1, controller 0 (pid): /dt_control: must be a whole multiple"),
            std::string::npos)
      << e.detail;
}

}  // namespace
}  // namespace octosim::sweep
