#include "learning/env_setup.hpp"

#include <numbers>

#include "sweep/counter_rng.hpp"
#include "sweep/sweep_pointer.hpp"

namespace octosim::learning {

using nlohmann::json;

namespace {

constexpr std::int64_t kCases = 1000000000000000;  // 10^15: the sweep reader's largest random.n

// A sweep's error at /random/draws/... is the option's at /randomize/...
std::vector<config::FieldError> as_options(std::vector<config::FieldError> errors) {
  const std::string from = "/random/draws";
  for (auto& e : errors) {
    if (e.pointer.starts_with(from))
      e.pointer = "/randomize" + e.pointer.substr(from.size());
    else if (e.pointer.starts_with("/random") || e.pointer.starts_with("/base"))
      e.pointer = "/randomize";
  }
  return errors;
}

std::string first_message(const std::vector<config::FieldError>& c,
                          const std::vector<config::FieldError>& o) {
  if (!c.empty()) return "config: " + c.front().message();
  if (!o.empty()) return "options: " + o.front().message();
  return "bad environment";
}

std::vector<double> action_low_of(const EnvOptions& o, const config::RunConfig& base) {
  constexpr double pi = std::numbers::pi;
  switch (o.action) {
    case ActionLevel::thrusts:
      return std::vector<double>(sim::kRotors, 0.0);
    case ActionLevel::attitude: {
      const double tilt = base.controller.tilt_max;
      return {0.0, -tilt, -tilt, -pi};
    }
    case ActionLevel::position:
      return {-1000.0, -1000.0, 0.0, -pi};
  }
  return {};
}

std::vector<double> action_high_of(const EnvOptions& o, const config::RunConfig& base) {
  constexpr double pi = std::numbers::pi;
  const double fmax = base.plant.thrust_max;
  switch (o.action) {
    case ActionLevel::thrusts:
      return std::vector<double>(sim::kRotors, fmax);
    case ActionLevel::attitude: {
      const double tilt = base.controller.tilt_max;
      return {sim::kRotors * fmax, tilt, tilt, pi};
    }
    case ActionLevel::position:
      return {1000.0, 1000.0, 1000.0, pi};
  }
  return {};
}

// What a flight has that an episode does not fly is refused by its field, not left out in silence.
void refuse_unmodelled(const config::RunConfig& c) {
  std::vector<config::FieldError> errors;
  if (c.battery.enabled)
    errors.push_back({"/battery/enabled", "the environment has no battery: must be false"});
  if (c.power.split != sim::SplitMode::allocator)
    errors.push_back({"/power/split", "the environment splits no thrust for power: must be allocator"});
  if (c.plant.air.coaxial.allocator_prior)
    errors.push_back({"/plant/aero/coaxial/allocator_prior",
                      "the environment's allocator has no air prior: must be false"});
  if (c.fdi.enabled)
    errors.push_back({"/fdi/enabled", "the environment runs no fault detector: must be false"});
  if (!errors.empty()) throw SetupError{std::move(errors), {}};
}

}  // namespace

SetupError::SetupError(std::vector<config::FieldError> config_errors,
                       std::vector<config::FieldError> option_errors)
    : std::runtime_error(first_message(config_errors, option_errors)),
      config(std::move(config_errors)),
      options(std::move(option_errors)) {}

std::uint64_t episode_seed(std::uint64_t seed, std::uint64_t k) {
  if (k == 0) return seed;
  return sweep::counter_bits(seed, k, sweep::stream_of("episode"), 0) >> 11;  // < 2^53, a seed field's range
}

EnvSetup::EnvSetup(const json& config_doc, const json& options_doc) {
  OptionsParse op = parse_env_options(options_doc);
  if (!op.ok()) throw SetupError{{}, op.errors};
  options_ = op.options;
  config::ParseResult cr = config::parse_run_config(config_doc);
  if (!cr.ok()) throw SetupError{cr.errors, {}};
  base_ = *cr.config;
  refuse_unmodelled(base_);
  low_ = action_low_of(options_, base_);
  high_ = action_high_of(options_, base_);
  const auto type = base_.controller.type;
  if (options_.action == ActionLevel::attitude && type != control::ControllerType::it2_adaptive &&
      type != control::ControllerType::t1_adaptive)
    throw SetupError{{},
                     {{"/action",
                       "attitude flies the adaptive controller's attitude loops: it needs "
                       "controller.type it2_adaptive or t1_adaptive"}}};
  if (options_.randomize.empty()) return;
  for (auto it = options_.randomize.begin(); it != options_.randomize.end(); ++it)
    for (const char* fixed : {"/dt_plant", "/dt_control", "/seed"})
      if (sweep::under(it.key(), fixed))
        throw SetupError{{},
                         {{"/randomize/" + config::escape_pointer_token(it.key()),
                           std::string(fixed + 1) + " cannot be drawn: every vehicle steps on one clock, "
                                                    "and the seed is the episode's"}}};
  const json spec = {
      {"base", config_doc},
      {"controllers", json::array({config::to_json(base_)["controller"]["type"]})},
      {"random", {{"n", kCases}, {"seed", options_.randomize_seed}, {"draws", options_.randomize}}},
      {"max_cases", kCases}};
  sweep::SweepLimits limits;
  limits.hard_max_cases = kCases;
  limits.validate_cases = false;  // 10^15 of them: each is parsed at its reset instead
  sweep::PlanResult pr = sweep::load_sweep(spec, limits);
  if (!pr.ok()) throw SetupError{{}, as_options(pr.errors)};
  draws_ = std::move(*pr.plan);
  (void)episode_config(0);  // a draw through something the config lacks fails here, not at a reset
}

config::RunConfig EnvSetup::episode_config(std::uint64_t seed) const {
  if (!draws_) {
    config::RunConfig c = base_;
    c.seed = seed;
    return c;
  }
  config::ParseResult r = draws_->flight_config(static_cast<std::int64_t>(seed % kCases), 0);
  if (!r.ok()) {
    std::vector<config::FieldError> errors;
    for (auto& fe : r.errors)
      errors.push_back({"/randomize", "episode seed " + std::to_string(seed) + ": " + fe.message()});
    throw SetupError({}, std::move(errors));
  }
  r.config->seed = seed;
  refuse_unmodelled(*r.config);  // a draw may turn on what the base config leaves off
  return *r.config;
}

int EnvSetup::action_size() const {
  return options_.action == ActionLevel::thrusts ? sim::kRotors : 4;
}

}  // namespace octosim::learning
