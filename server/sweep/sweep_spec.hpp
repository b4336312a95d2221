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
/// Cases. There are G × R cases, G the product of the grid's list lengths (1 without a grid),
/// R = max(1, random.n). Case k is grid combination g = k / R (the grid's pointers in sorted
/// order, the last varying fastest) and random draw r = k % R. Draw r's values depend only on
/// (random.seed, r, the pointer) through the counter-based generator of counter_rng.hpp: never on
/// a shard, a worker count or an order; and every grid combination sees the same R draws
/// (common random numbers), so grid points compare on paired draws as controllers do. Each
/// flight's `seed` (sensor noise, turbulence...) is drawn the same way from (random.seed, r), so it
/// is paired too; a `/seed` in the grid or the draws overrides it.
///
/// A flight (case k, controller c) is an ordinary run config document: `base`, then controller
/// c (a type string sets /controller/type; an object is merged into /controller, RFC 7396), then
/// the seed, then the grid's values, then the draws, each set at its pointer. A pointer names a
/// field of the run config: through an object it creates what is missing (objects merge with the
/// preset); through a list it edits the list the case would have, filled from the scenario when
/// `base` does not give it (`/faults/0/t` on rotor_failure moves the preset's fault).
///
/// Every flight of every case is built and parsed before anything flies. Errors are
/// config::FieldError, as a run config's, with the pointer into the spec (a bad grid value is
/// `/grid/~1plant~1mass/2`, a bad draw `/random/draws/~1plant~1mass`, a field of base
/// `/base/...`) and a detail naming the case, the controller and the run config's own pointer.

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
/// Every metric path a flight has: the numeric leaves of the metrics JSON ("rmse/x", "max_tilt",
/// "settling_time/z", ...), in that JSON's order.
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

class SweepPlan;
struct PlanResult;

/// A validated spec, ready to fly: what each case and flight is. Cheap to copy; const.
class SweepPlan {
 public:
  /// Builds each controller's base (base + controller), then, unless limits.validate_cases is
  /// false, every flight of every case, parsing it as a run config.
  static PlanResult make(SweepSpec spec, const SweepLimits& limits = {});

  const SweepSpec& spec() const { return spec_; }
  const std::string& hash() const { return hash_; }
  std::int64_t grid_size() const { return grid_size_; }
  std::int64_t random_size() const { return spec_.n_random > 0 ? spec_.n_random : 1; }
  std::int64_t n_cases() const { return grid_size_ * random_size(); }
  int n_controllers() const { return static_cast<int>(spec_.controllers.size()); }
  std::int64_t n_flights() const { return n_cases() * n_controllers(); }

  /// The controller's name in reports: its type, with "#c" appended when two share it.
  const std::string& controller_label(int c) const { return labels_[static_cast<std::size_t>(c)]; }
  /// The pointers a case sets, as the CSV's columns: the grid's, then the draws', each sorted.
  const std::vector<std::string>& param_pointers() const { return param_pointers_; }
  /// Case k's values: pointer -> value.
  nlohmann::json params(std::int64_t k) const;
  /// The seed flight (k, c) runs with, for every c.
  std::uint64_t flight_seed(std::int64_t k) const;
  /// The run config document of flight (k, c), or the error that stops it being built (a
  /// pointer through something that is not there), with the run config's pointer.
  std::optional<FieldError> flight_document(std::int64_t k, int c, nlohmann::json& out) const;
  /// Flight (k, c) parsed: the config, or its errors (pointers into the run config).
  config::ParseResult flight_config(std::int64_t k, int c) const;
  /// The spec pointer of an error in flight (k, c)'s run config at `run_pointer`.
  std::string spec_pointer(int c, const std::string& run_pointer, std::string_view detail,
                           std::int64_t k) const;

 private:
  SweepPlan() = default;
  nlohmann::json draw_value(std::size_t j, std::int64_t r) const;
  std::size_t grid_index(std::int64_t k, std::size_t axis) const;

  SweepSpec spec_;
  std::string hash_;
  std::int64_t grid_size_ = 1;
  std::vector<std::int64_t> grid_strides_;
  std::vector<nlohmann::json> bases_;     // per controller: base + controller, as given
  std::vector<nlohmann::json> expanded_;  // per controller: that, normalised (to_json)
  std::vector<std::string> labels_;
  std::vector<std::string> param_pointers_;
  std::vector<std::vector<std::string>> grid_tokens_, draw_tokens_, same_tokens_;
  std::vector<std::pair<bool, std::size_t>> same_sources_;  // (a grid axis?, its index) per same
  std::vector<std::uint64_t> draw_streams_;
};

struct PlanResult {
  std::optional<SweepPlan> plan;
  std::vector<FieldError> errors;
  bool ok() const { return plan.has_value(); }
};

/// parse_sweep_spec then SweepPlan::make.
PlanResult load_sweep(const nlohmann::json& doc, const SweepLimits& limits = {});
/// The same from JSON text (nesting deeper than 64 refused); a syntax error has pointer "".
PlanResult load_sweep_text(std::string_view text, const SweepLimits& limits = {});

}  // namespace octosim::sweep
