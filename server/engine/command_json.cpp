#include "engine/command_json.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

namespace octosim::engine {

using nlohmann::json;

namespace {

using config::shortest;

/// Reads the fields of one command object; each field read is remembered so that unknown
/// fields can be reported.
class Fields {
 public:
  Fields(const json& doc, std::vector<config::FieldError>& errors) : doc_(doc), errors_(errors) {}

  void number(const char* key, double& out, double lo, double hi, bool required = false) {
    seen_.emplace_back(key);
    auto it = doc_.find(key);
    if (it == doc_.end()) {
      if (required) errors_.push_back({std::string("/") + key, "is required"});
      return;
    }
    if (!it->is_number()) {
      errors_.push_back({std::string("/") + key, "must be a number"});
      return;
    }
    const double v = it->get<double>();
    if (!(v >= lo && v <= hi)) {
      errors_.push_back({std::string("/") + key,
                         "must be in [" + shortest(lo) + ", " + shortest(hi) + "], got " + shortest(v)});
      return;
    }
    out = v;
  }

  void integer(const char* key, int& out, int lo, int hi) {
    double v = out;
    const std::size_t before = errors_.size();
    number(key, v, lo, hi, true);
    if (errors_.size() != before) return;
    if (std::floor(v) != v) {
      errors_.push_back({std::string("/") + key, "must be an integer, got " + shortest(v)});
      return;
    }
    out = static_cast<int>(v);
  }

  void boolean(const char* key, bool& out) {
    seen_.emplace_back(key);
    auto it = doc_.find(key);
    if (it == doc_.end()) return;
    if (!it->is_boolean()) {
      errors_.push_back({std::string("/") + key, "must be true or false"});
      return;
    }
    out = it->get<bool>();
  }

  template <std::size_t N>
  void vector(const char* key, std::array<double, N>& out, double bound) {
    seen_.emplace_back(key);
    auto it = doc_.find(key);
    if (it == doc_.end()) {
      errors_.push_back({std::string("/") + key, "is required"});
      return;
    }
    if (!it->is_array() || it->size() != N) {
      errors_.push_back({std::string("/") + key, "must be an array of " + std::to_string(N) + " numbers"});
      return;
    }
    for (std::size_t i = 0; i < N; ++i) {
      const json& e = (*it)[i];
      const std::string p = std::string("/") + key + "/" + std::to_string(i);
      if (!e.is_number()) {
        errors_.push_back({p, "must be a number"});
      } else if (std::abs(e.get<double>()) > bound) {
        errors_.push_back({p, "must be in [" + shortest(-bound) + ", " + shortest(bound) + "], got " +
                                  shortest(e.get<double>())});
      } else {
        out[i] = e.get<double>();
      }
    }
  }

  void finish() {
    for (auto it = doc_.begin(); it != doc_.end(); ++it) {
      bool known = false;
      for (const auto& k : seen_) known = known || k == it.key();
      if (!known) errors_.push_back({"/" + it.key(), "unknown field"});
    }
  }
  void claim(const char* key) { seen_.emplace_back(key); }

 private:
  const json& doc_;
  std::vector<config::FieldError>& errors_;
  std::vector<std::string> seen_;
};

constexpr double kMaxPosition = 1000.0;

}  // namespace

CommandParse parse_command(const json& doc, bool require_type) {
  CommandParse out;
  auto& errors = out.errors;
  if (!doc.is_object()) {
    errors.push_back({"", "a command must be a JSON object"});
    return out;
  }
  Fields f(doc, errors);
  f.claim("type");
  if (auto it = doc.find("type"); it != doc.end()) {
    if (*it != "command") errors.push_back({"/type", "must be \"command\""});
  } else if (require_type) {
    errors.push_back({"/type", "is required (\"command\")"});
  }
  Command cmd;
  f.claim("id");
  if (auto it = doc.find("id"); it != doc.end()) {
    if (!it->is_string() || it->get_ref<const std::string&>().size() > 100)
      errors.push_back({"/id", "must be a string of at most 100 characters"});
    else
      cmd.id = it->get<std::string>();
  }
  f.claim("command");
  auto it = doc.find("command");
  if (it == doc.end() || !it->is_string()) {
    errors.push_back(
        {"/command",
         "must be one of \"setpoint\", \"pause\", \"resume\", \"pace\", \"gust\", \"fault\", \"mass\""});
    return out;
  }
  const std::string& name = it->get_ref<const std::string&>();
  if (name == "setpoint") {
    SetpointCommand c;
    f.number("x", c.target[0], -kMaxPosition, kMaxPosition, true);
    f.number("y", c.target[1], -kMaxPosition, kMaxPosition, true);
    f.number("z", c.target[2], 0.0, kMaxPosition, true);
    f.number("psi", c.target[3], -M_PI, M_PI);
    f.number("blend", c.blend, 0.01, 600.0);
    cmd.body = c;
  } else if (name == "pause") {
    cmd.body = PauseCommand{};
  } else if (name == "resume") {
    cmd.body = ResumeCommand{};
  } else if (name == "pace") {
    PaceCommand c;
    f.number("value", c.value, 0.0, 1000.0, true);
    cmd.body = c;
  } else if (name == "gust") {
    GustCommand c;
    f.vector("accel", c.accel, 100.0);
    f.number("duration", c.duration, 0.001, 600.0, true);
    cmd.body = c;
  } else if (name == "fault") {
    FaultCommand c;
    f.integer("rotor", c.rotor, 1, 8);
    f.number("effectiveness", c.effectiveness, 0.0, 1.0, true);
    f.boolean("known_to_allocator", c.known_to_allocator);
    cmd.body = c;
  } else if (name == "mass") {
    MassCommand c;
    f.number("scale", c.scale, 0.1, 10.0, true);
    cmd.body = c;
  } else {
    errors.push_back({"/command",
                      "must be one of \"setpoint\", \"pause\", \"resume\", \"pace\", \"gust\", \"fault\", "
                      "\"mass\", got \"" +
                          name.substr(0, 40) + "\""});
    return out;
  }
  f.finish();
  if (errors.empty()) out.command = std::move(cmd);
  return out;
}

}  // namespace octosim::engine
