#include "learning/env_options.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>
#include <utility>

namespace octosim::learning {

using config::FieldError;
using config::shortest;
using nlohmann::json;

namespace {

// Each enum's names and each reward weight's key, once for the parser and for to_json.
constexpr std::pair<const char*, ActionLevel> kActionNames[] = {{"thrusts", ActionLevel::thrusts},
                                                                {"attitude", ActionLevel::attitude},
                                                                {"position", ActionLevel::position}};
constexpr std::pair<const char*, ObservationSource> kObservationNames[] = {
    {"true", ObservationSource::truth}, {"estimated", ObservationSource::estimated}};
// Every weight is ≥ 0 but alive, a reward per step that may be negative.
constexpr std::pair<const char*, double RewardWeights::*> kRewardWeights[] = {
    {"alive", &RewardWeights::alive},
    {"position", &RewardWeights::position},
    {"velocity", &RewardWeights::velocity},
    {"attitude", &RewardWeights::attitude},
    {"yaw", &RewardWeights::yaw},
    {"rates", &RewardWeights::rates},
    {"effort", &RewardWeights::effort},
    {"change", &RewardWeights::change},
    {"terminated", &RewardWeights::terminated}};

template <class E, std::size_t N>
const char* name_of(const std::pair<const char*, E> (&names)[N], E value) {
  for (const auto& [n, v] : names)
    if (v == value) return n;
  return "?";
}

}  // namespace

const char* to_string(ActionLevel a) {
  return name_of(kActionNames, a);
}

const char* to_string(ObservationSource o) {
  return name_of(kObservationNames, o);
}

namespace {

class Reader {
 public:
  std::vector<FieldError> errors;

  // The object at `where`, with every key checked against `known`.
  bool object(const json& j, const std::string& where, const std::set<std::string>& known) {
    if (!j.is_object()) return fail(where, "must be an object");
    for (auto it = j.begin(); it != j.end(); ++it)
      if (!known.contains(it.key())) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        fail(where + "/" + config::escape_pointer_token(it.key()), "unknown option (known: " + list + ")");
      }
    return true;
  }

  void number(const json& j, const char* key, const std::string& where, double& out, double lo, double hi,
              const char* unit) {
    auto it = j.find(key);
    if (it == j.end()) return;
    const std::string p = where + "/" + key;
    if (!it->is_number()) return (void)fail(p, "must be a number");
    const double v = it->get<double>();
    if (!(v >= lo && v <= hi))
      return (void)fail(p, "must be in [" + shortest(lo) + ", " + shortest(hi) + "]" + unit + ", got " +
                               shortest(v) + unit);
    out = v;
  }

  void integer(const json& j, const char* key, const std::string& where, long long& out, long long lo,
               long long hi) {
    auto it = j.find(key);
    if (it == j.end()) return;
    const std::string p = where + "/" + key;
    if (!it->is_number_integer() && !it->is_number_unsigned()) return (void)fail(p, "must be an integer");
    const double v = it->get<double>();
    if (!(v >= static_cast<double>(lo) && v <= static_cast<double>(hi)))
      return (void)fail(
          p, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + shortest(v));
    out = it->get<long long>();
  }

  void boolean(const json& j, const char* key, const std::string& where, bool& out) {
    auto it = j.find(key);
    if (it == j.end()) return;
    if (!it->is_boolean()) return (void)fail(where + "/" + key, "must be true or false");
    out = it->get<bool>();
  }

  template <class E, std::size_t N>
  void choice(const json& j, const char* key, E& out, const std::pair<const char*, E> (&names)[N]) {
    auto it = j.find(key);
    if (it == j.end()) return;
    std::string list;
    for (const auto& [n, v] : names) {
      list += (list.empty() ? "" : ", ") + std::string(n);
      if (it->is_string() && it->get<std::string>() == n) {
        out = v;
        return;
      }
    }
    fail(std::string("/") + key, "must be one of " + list + ", got " + it->dump());
  }

  bool fail(const std::string& pointer, std::string detail) {
    errors.push_back({pointer, std::move(detail)});
    return false;
  }
};

}  // namespace

OptionsParse parse_env_options(const json& doc) {
  OptionsParse r;
  EnvOptions& o = r.options;
  Reader rd;
  if (doc.is_null()) return r;  // no options: the defaults
  if (!rd.object(doc, "",
                 {"action", "observation", "control_steps", "reward", "termination", "randomize",
                  "randomize_seed"})) {
    r.errors = rd.errors;
    return r;
  }
  rd.choice(doc, "action", o.action, kActionNames);
  rd.choice(doc, "observation", o.observation, kObservationNames);
  long long steps = o.control_steps;
  rd.integer(doc, "control_steps", "", steps, 1, 100000);
  o.control_steps = static_cast<int>(steps);
  if (auto it = doc.find("reward"); it != doc.end()) {
    std::set<std::string> keys;
    for (const auto& [k, m] : kRewardWeights) keys.insert(k);
    if (rd.object(*it, "/reward", keys))
      for (const auto& [k, m] : kRewardWeights)
        rd.number(*it, k, "/reward", o.reward.*m, m == &RewardWeights::alive ? -1e9 : 0.0, 1e9, "");
  }
  if (auto it = doc.find("termination"); it != doc.end()) {
    if (rd.object(*it, "/termination", {"max_tilt", "max_position_error", "ground", "max_episode_steps"})) {
      Termination& t = o.termination;
      rd.number(*it, "max_tilt", "/termination", t.max_tilt, 0.0, std::numbers::pi, " rad");
      rd.number(*it, "max_position_error", "/termination", t.max_position_error, 0.0, 1e9, " m");
      rd.boolean(*it, "ground", "/termination", t.ground);
      rd.integer(*it, "max_episode_steps", "/termination", t.max_episode_steps, 1,
                 std::numeric_limits<long long>::max() / 2);
    }
  }
  if (auto it = doc.find("randomize"); it != doc.end()) {
    // Its keys are run config pointers, read by the sweep's own reader (EnvSetup).
    if (it->is_object())
      o.randomize = *it;
    else
      rd.fail("/randomize", "must be an object of JSON Pointer -> draw");
  }
  long long seed = 0;
  rd.integer(doc, "randomize_seed", "", seed, 0, (1LL << 53));
  o.randomize_seed = static_cast<std::uint64_t>(seed);
  r.errors = rd.errors;
  return r;
}

json to_json(const EnvOptions& o) {
  json reward = json::object();
  for (const auto& [k, m] : kRewardWeights) reward[k] = o.reward.*m;
  const Termination& t = o.termination;
  return {{"action", to_string(o.action)},
          {"observation", to_string(o.observation)},
          {"control_steps", o.control_steps},
          {"reward", reward},
          {"termination",
           {{"max_tilt", t.max_tilt},
            {"max_position_error", t.max_position_error},
            {"ground", t.ground},
            {"max_episode_steps", t.max_episode_steps}}},
          {"randomize", o.randomize},
          {"randomize_seed", o.randomize_seed}};
}

}  // namespace octosim::learning
