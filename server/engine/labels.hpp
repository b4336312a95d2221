#pragma once
/// The one label table: every metric a run report can hold and every run-config field, each with
/// a human label and its unit. GET /api/labels and `octosim labels` serve it, the dashboard shows
/// its labels instead of keys and JSON Pointers, and the README's metric list is rendered from it
/// (scripts/gen-metric-list.sh).

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

namespace octosim::engine {

/// A group of metrics the README lists as one row: "rmse" (six axes), "max_tilt" (one value).
struct MetricFamily {
  std::string name;     // "rmse", "estimation/position_rmse"
  std::string label;    // "RMSE"
  std::string units;    // for people, all axes: "m (x, y, z), rad (φ, θ, ψ)"
  std::string meaning;  // how it is computed
};

struct MetricLabel {
  std::string path;    // as in metric_paths(): "rmse/x"
  std::string family;  // its MetricFamily's name
  std::string label;   // "RMSE x"
  std::string unit;    // "m"; "1" a fraction (the dashboard shows %), "" a plain number or count
};

const std::vector<MetricFamily>& metric_families();
/// One label per path of metric_paths(), in its order (a path without one is a bug: it throws).
const std::vector<MetricLabel>& metric_labels();

/// {"metric_families": [...], "metrics": [...], "fields": [...]}: the body of GET /api/labels.
nlohmann::json labels_json();

}  // namespace octosim::engine
