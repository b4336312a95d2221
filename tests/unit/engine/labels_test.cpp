#include "engine/labels.hpp"

#include <gtest/gtest.h>

#include <set>

#include "config/field_labels.hpp"
#include "engine/run_report.hpp"

namespace octosim::engine {
namespace {

TEST(Labels, EveryMetricPathHasOneLabelInTheReportsOrder) {
  const auto& labels = metric_labels();
  const auto& paths = metric_paths();
  ASSERT_EQ(labels.size(), paths.size());
  std::set<std::string> families;
  for (const MetricFamily& f : metric_families()) families.insert(f.name);
  for (std::size_t i = 0; i < paths.size(); ++i) {
    EXPECT_EQ(labels[i].path, paths[i]);
    EXPECT_FALSE(labels[i].label.empty()) << paths[i];
    EXPECT_TRUE(families.count(labels[i].family)) << paths[i];
  }
}

TEST(Labels, PerAxisMetricsCarryTheirAxisAndItsUnit) {
  std::map<std::string, MetricLabel> by;
  for (const MetricLabel& m : metric_labels()) by[m.path] = m;
  EXPECT_EQ(by["rmse/x"].label, "RMSE x");
  EXPECT_EQ(by["rmse/x"].unit, "m");
  EXPECT_EQ(by["rmse/psi"].label, "RMSE ψ");
  EXPECT_EQ(by["rmse/psi"].unit, "rad");
  EXPECT_EQ(by["ghat/y"].unit, "m/s²");
  EXPECT_EQ(by["ghat/theta"].unit, "1/(kg m²)");
  EXPECT_EQ(by["estimation/nees_mean_bounds/1"].label, "NEES mean bound high");
}

TEST(Labels, FieldPointersAreUniqueAndNamedForPeople) {
  std::map<std::string, config::FieldLabel> by;
  for (const config::FieldLabel& f : config::field_labels())
    EXPECT_TRUE(by.emplace(f.pointer, f).second) << f.pointer;
  EXPECT_EQ(by.at("/disturbances/wind_scale").label, "wind scale");
  EXPECT_EQ(by.at("/disturbances/wind_accel/2").label, "wind accel z");
  EXPECT_EQ(by.at("/disturbances/wind_accel/2").unit, "m/s²");
  EXPECT_EQ(by.at("/controller/pid/z/kp").label, "k_p (pid z)");
  EXPECT_EQ(by.at("/controller/prior/mass").label, "mass (prior)");
  // every reference type's fields, though the default reference has one type
  EXPECT_TRUE(by.count("/reference/type"));
  EXPECT_TRUE(by.count("/reference/waypoints/*/t"));
}

}  // namespace
}  // namespace octosim::engine
