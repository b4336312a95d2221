#pragma once
/// A sweep's plan: the cases and flights of a parsed spec (sweep_spec.hpp).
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

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "sweep/sweep_spec.hpp"

namespace octosim::sweep {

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
  /// The controller a client names, by its label ("pid", "pid#2") or its index ("1"); nullopt
  /// for neither.
  std::optional<int> controller_index(std::string_view label_or_index) const;
  /// Every controller followed by its index in parentheses ("it2_adaptive, index 0" …), for a message.
  std::string controller_list() const;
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
