#pragma once
/// The sweep spec (issue 12): many flights from one JSON document, validated like a run config.
///
///   {"base": {"scenario": "paper", "duration": 20},          a run config, every case's start
///    "controllers": ["it2_adaptive", {"type": "pid"}],          each case flown by each (paired)
///    "grid": {"/plant/mass": [1.2, 1.6, 2.0]},                  JSON Pointer -> values, full factorial
///    "random": {"n": 100, "seed": 7, "draws": {"/faults/0/t": {"dist": "uniform", "min": 10, "max": 30}}},
///    "metrics": ["rmse/x", "max_abs_error/x"],                  default: default_metrics()
///    "success": {"max_abs_error": {"x": 0.1, "y": 0.1, "z": 0.1}},
///    "same": {"/plant/Iy": "/plant/Ix"},                          a field moved with a grid axis or draw
///    "telemetry": "none",                                       or {"every": N} or "failures"
///    "max_cases": 100000}
///
///
/// The spec is read (parse_sweep_spec, sweep_spec_reader.cpp) into a SweepSpec; sweep_plan.hpp
/// turns it into cases and flights.

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "config/run_config.hpp"
#include "config/run_config_json.hpp"
#include "sim/metrics.hpp"

namespace octosim::sweep {

using config::escape_pointer_token;  // one JSON Pointer escape, the run config's
using config::FieldError;

enum class Dist { uniform, normal, loguniform, integer, choice };

/// One random draw's distribution.
///   uniform [min, max]; loguniform: exp(uniform[ln min, ln max]), 0 < min;
///   integer: uniform on min, min + 1, ..., max (both included);
///   normal(mean, sd), optionally truncated to [min, max] by resampling: attempt i uses the
///     uniforms 2i and 2i + 1 of the draw (Box–Muller), the first attempt inside the bounds is
///     taken (a value inside them is the one the untruncated draw gives). The bounds must keep
///     at least kMinNormalMass of the distribution; after kMaxNormalAttempts (never reached then
///     in practice) the last attempt is clamped;
///   choice: one of `values`, each equally likely.
struct Distribution {
  Dist dist = Dist::uniform;
  double min = 0.0, max = 0.0;
  bool has_min = false, has_max = false;  // normal: truncated below / above
  double mean = 0.0, sd = 1.0;            // normal
  std::vector<nlohmann::json> values;     // choice
};

/// "uniform", "normal", ...: the `dist` of the spec.
const char* dist_name(Dist d);

inline constexpr double kMinNormalMass = 1e-3;
inline constexpr int kMaxNormalAttempts = 100000;

struct RandomDraw {
  std::string pointer;  // into the run config
  Distribution distribution;
};

struct GridAxis {
  std::string pointer;  // into the run config
  std::vector<nlohmann::json> values;
};

/// A field that takes, in every case, the value a grid axis or a draw sets elsewhere: `"same":
/// {"/controller/y/c": "/controller/x/c"}` moves y's gain with x's (one axis of the study, not
/// two). Not a parameter of its own (the CSV's columns are the grid's and the draws').
struct SameAs {
  std::string pointer;  // into the run config
  std::string source;   // a pointer of the grid or of the draws
};

/// What telemetry a flight keeps: none (metrics only), every flight's rows one every N control
/// steps (its record_every set to N), or the rows of the flights that are not a success (at the
/// flight's own record_every).
enum class TelemetryKeep { none, every, failures };
struct TelemetryPolicy {
  TelemetryKeep keep = TelemetryKeep::none;
  int every = 1;  // TelemetryKeep::every
};

/// A flight is a success when it completed and, for each axis given, its max |error| over
/// t ≥ 5 s (the metric max_abs_error) is at most the threshold [m, or rad for psi, phi, theta].
/// A flight succeeds when it completes and each threshold holds. max_abs_error is measured over
/// t >= 5 s: a flight that ends earlier has none, and is judged on its completion alone.
struct SuccessRule {
  std::array<std::optional<double>, sim::kMetricAxes> max_abs_error{};
};

inline constexpr std::int64_t kDefaultMaxCases = 100000;
inline constexpr std::int64_t kHardMaxCases = 1000000;
inline constexpr std::size_t kMaxControllers = 16;
inline constexpr std::size_t kMaxGridValues = 100000;

struct SweepLimits {
  std::int64_t hard_max_cases = kHardMaxCases;  // no spec may ask for more (its max_cases included)
  std::size_t max_errors = 20;                  // distinct errors reported at most
  bool validate_cases = true;                   // false: build the plan without parsing every flight
};

struct SweepSpec {
  std::string name;
  nlohmann::json base = nlohmann::json::object();  // a run config document, with `scenario`
  std::vector<nlohmann::json> controllers;         // each a type string or an object
  std::vector<GridAxis> grid;                      // sorted by pointer
  std::int64_t n_random = 0;
  std::uint64_t seed = 1;
  std::vector<RandomDraw> draws;  // sorted by pointer
  std::vector<SameAs> same;       // sorted by pointer
  std::vector<std::string> metrics;
  SuccessRule success;
  TelemetryPolicy telemetry;
  std::int64_t max_cases = kDefaultMaxCases;
};

/// The headline metrics aggregated when the spec names none: rmse of x, y, z, psi; max |error|
/// (t ≥ 5 s) of x, y, z; max_tilt, chattering, saturation_fraction, effort.
const std::vector<std::string>& default_metrics();
/// x, y and z within 0.1 m after 5 s.
SuccessRule default_success();
/// Every metric path a flight's run report can hold (engine::metric_paths: "rmse/x",
/// "settling_time/z", "estimation/nees_mean", "fdi/detections", ...), in that JSON's order. A
/// flight without the block (fdi/* without fdi.enabled) records the metric as missing.
const std::vector<std::string>& known_metrics();
/// The value of metric `path` in a metrics JSON object (engine::metrics_to_json); nullopt for a
/// null (an undefined settling time) or a missing one.
std::optional<double> metric_value(const nlohmann::json& metrics, std::string_view path);

struct SpecParse {
  std::optional<SweepSpec> spec;
  std::vector<FieldError> errors;
  bool ok() const { return spec.has_value(); }
};

/// The spec's structure (fields, types, distributions, pointer syntax, case count against the
/// caps); the flights themselves are checked by SweepPlan::make.
SpecParse parse_sweep_spec(const nlohmann::json& doc, const SweepLimits& limits = {});
/// The normalised spec: every field, defaults filled in; parse_sweep_spec reads it back as is.
nlohmann::json to_json(const SweepSpec& spec);
/// The spec's identity: store::config_hash (FNV-1a 64, hex) of its normalised JSON.
std::string spec_hash(const SweepSpec& spec);

}  // namespace octosim::sweep
