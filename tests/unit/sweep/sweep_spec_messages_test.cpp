// How a sweep spec's errors say numbers and what they got (issue 21, finding 16), and how a
// client names a controller (finding 10).
#include <gtest/gtest.h>

#include "sweep/sweep_plan.hpp"

namespace octosim::sweep {
namespace {

using nlohmann::json;

json minimal() {
  return json{{"base", {{"scenario", "hover"}, {"duration", 1.0}}}, {"controllers", {"pid"}}};
}

FieldError first_error(const json& doc) {
  PlanResult r = load_sweep(doc);
  EXPECT_FALSE(r.ok());
  if (r.errors.empty()) return {"<none>", "<none>"};
  return r.errors.front();
}

TEST(SweepSpecMessagesTest, CountsAreWholeNumbersNeverExponents) {
  json doc = minimal();
  doc["random"] = {{"n", 200000}};
  FieldError e = first_error(doc);
  EXPECT_EQ(e.pointer, "/random/n");
  EXPECT_EQ(e.detail, "the sweep has 200000 cases (grid 1 x random 200000), more than max_cases (100000)");

  doc["random"] = {{"n", 1000}};
  doc["grid"] = {{"/plant/mass", json::array()}};
  doc["grid"]["/plant/mass"] = json::array();
  for (int i = 0; i < 1000; ++i) doc["grid"]["/plant/mass"].push_back(1.0 + i * 1e-4);
  e = first_error(doc);
  EXPECT_EQ(e.detail, "the sweep has 1000000 cases (grid 1000 x random 1000), more than max_cases (100000)");

  doc = minimal();
  doc["telemetry"] = {{"every", 2000000}};
  EXPECT_EQ(first_error(doc).detail, "must be in [1, 1000000], got 2000000");
  doc = minimal();
  doc["random"] = {{"n", -300000}};
  EXPECT_EQ(first_error(doc).detail, "must be >= 0, got -300000");
  doc["random"] = {{"n", 2.5}};
  EXPECT_EQ(first_error(doc).detail, "must be an integer, got 2.5");
  doc["random"] = {{"n", 1e300}};
  EXPECT_EQ(first_error(doc).detail, "must be an integer of at most 2^53 in magnitude, got 1e300");
}

TEST(SweepSpecMessagesTest, WhatWasGotIsSaidPrecisely) {
  json doc = minimal();
  doc["grid"] = {{"/plant/mass", json::array()}};
  EXPECT_EQ(first_error(doc).detail, "must be a non-empty list of values, got an empty array");
  doc["grid"] = {{"/plant/mass", json::object()}};
  EXPECT_EQ(first_error(doc).detail, "must be a non-empty list of values, got an empty object");
  doc["grid"] = {{"/plant/mass", 300000}};
  EXPECT_EQ(first_error(doc).detail, "must be a non-empty list of values, got 300000");
  doc = minimal();
  doc["controllers"] = json::array();
  EXPECT_EQ(first_error(doc).detail,
            "must be a non-empty list of controller types or objects, got an empty array");
  doc["controllers"] = true;
  EXPECT_EQ(first_error(doc).detail, "must be a non-empty list of controller types or objects, got true");
  doc = minimal();
  doc["random"] = {1, 2};
  EXPECT_EQ(first_error(doc).detail,
            "must be an object {\"n\", \"seed\", \"draws\"}, got an array of 2 values");
  doc["random"] = {{"n", 2}, {"draws", {{"/plant/mass", {{"dist", "choice"}, {"values", {{"a", 1}}}}}}}};
  EXPECT_EQ(first_error(doc).detail, "must be a non-empty list, got an object");
  doc = minimal();
  doc["metrics"] = {nullptr};
  EXPECT_EQ(first_error(doc).detail, "must be a metric path such as \"rmse/x\", got null");
  doc["metrics"] = {2.0000000000000004};
  EXPECT_EQ(first_error(doc).detail, "must be a metric path such as \"rmse/x\", got 2.0000000000000004");
}

TEST(SweepSpecMessagesTest, AControllerIsNamedByItsLabelOrItsIndex) {
  json doc = minimal();
  doc["controllers"] = {"it2_adaptive", "pid", {{"type", "pid"}, {"pid", {{"z", {{"kp", 80}}}}}}};
  PlanResult r = load_sweep(doc);
  ASSERT_TRUE(r.ok());
  const SweepPlan& p = *r.plan;
  EXPECT_EQ(p.controller_index("it2_adaptive"), 0);
  EXPECT_EQ(p.controller_index("pid#1"), 1);
  EXPECT_EQ(p.controller_index("pid#2"), 2);
  EXPECT_EQ(p.controller_index("0"), 0);
  EXPECT_EQ(p.controller_index("2"), 2);
  EXPECT_EQ(p.controller_index("pid"), std::nullopt);  // two share it: the label says which
  EXPECT_EQ(p.controller_index("3"), std::nullopt);
  EXPECT_EQ(p.controller_index("01"), std::nullopt);
  EXPECT_EQ(p.controller_index("-1"), std::nullopt);
  EXPECT_EQ(p.controller_index(""), std::nullopt);
  EXPECT_EQ(p.controller_list(), "it2_adaptive (0), pid#1 (1), pid#2 (2)");
}

}  // namespace
}  // namespace octosim::sweep
