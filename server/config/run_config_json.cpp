#include "config/run_config_json.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>

#include "config/fields.hpp"
#include "config/presets.hpp"
#include "config/validate_power.hpp"
#include "control/adaptive_controller.hpp"

namespace octosim::config {

using nlohmann::json;

std::string shortest(double x) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::scientific);
  const std::string sci(buf, r.ptr);
  if (!std::isfinite(x)) return sci;
  const auto e = sci.find('e');
  const int exponent = std::stoi(sci.substr(e + 1));
  // Plain digits wherever a reader takes them in at a glance (200000, not 2e+05; 0.0001, not
  // 1e-04), an exponent only for the very large and small, and never a padded one (1e-7, 1e21).
  if (exponent >= -5 && exponent <= 15) {
    r = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::fixed);
    return std::string(buf, r.ptr);
  }
  return sci.substr(0, e) + "e" + std::to_string(exponent);
}

std::string escape_pointer_token(std::string_view key) {
  std::string out;
  for (char ch : key) {
    if (ch == '~')
      out += "~0";
    else if (ch == '/')
      out += "~1";
    else
      out += ch;
  }
  return out;
}

std::string describe_json(const json& j) {
  switch (j.type()) {
    case json::value_t::string: {
      std::string s = j.get<std::string>();
      if (s.size() > 40) s = s.substr(0, 40) + "\u2026";
      return json(s).dump(-1, ' ', false, json::error_handler_t::replace);
    }
    case json::value_t::number_integer:
      return std::to_string(j.get<std::int64_t>());
    case json::value_t::number_unsigned:
      return std::to_string(j.get<std::uint64_t>());
    case json::value_t::number_float:
      return shortest(j.get<double>());
    case json::value_t::boolean:
      return j.get<bool>() ? "true" : "false";
    case json::value_t::null:
      return "null";
    case json::value_t::array:
      if (j.empty()) return "an empty array";
      return "an array of " + std::to_string(j.size()) + (j.size() == 1 ? " item" : " items");
    case json::value_t::object:
      if (j.empty()) return "an empty object";
      return "an object of " + std::to_string(j.size()) + (j.size() == 1 ? " field" : " fields");
    default:
      return j.type_name();
  }
}

namespace {

std::string got(const json& j) {
  return "got " + describe_json(j);
}

std::string describe_range(const Range& r) {
  const bool lo = std::isfinite(r.lo), hi = std::isfinite(r.hi);
  if (lo && hi)
    return std::string("must be in ") + (r.lo_open ? "(" : "[") + shortest(r.lo) + ", " + shortest(r.hi) +
           (r.hi_open ? ")" : "]");
  if (lo) return std::string("must be ") + (r.lo_open ? "> " : ">= ") + shortest(r.lo);
  if (hi) return std::string("must be ") + (r.hi_open ? "< " : "<= ") + shortest(r.hi);
  return "";
}

bool in_range(const Range& r, double x) {
  if (r.lo_open ? !(x > r.lo) : !(x >= r.lo)) return false;
  if (r.hi_open ? !(x < r.hi) : !(x <= r.hi)) return false;
  return true;
}

// " kg" after a number, or nothing when a field's unit is not one unit (per element of an
// array: "m, m, m, rad"; in the axis's own units: "axis accel"; dimensionless: "").
std::string unit_suffix(std::string_view unit) {
  if (unit.empty() || unit.find(',') != std::string_view::npos || unit.starts_with("axis") ||
      unit.find(" or ") != std::string_view::npos || unit.find("\u00d7") != std::string_view::npos)
    return "";
  return " " + std::string(unit);
}

/// Reads the fields of one JSON object into a struct, recording errors by JSON Pointer.
class JsonReader {
 public:
  JsonReader(const json& obj, std::string path, std::vector<FieldError>& errors)
      : obj_(obj), path_(std::move(path)), errors_(errors) {}

  ~JsonReader() = default;

  /// Reports every key of the object that no field claimed.
  void finish() {
    for (auto it = obj_.begin(); it != obj_.end(); ++it) {
      bool known = false;
      for (const auto& k : seen_) known = known || k == it.key();
      if (!known) error(it.key(), "unknown field");
    }
  }

  void number(const char* key, double& x, const Range& r, const char* unit, const char*) {
    const json* j = find(key);
    if (!j) return;
    if (!j->is_number()) return error(key, "must be a number, " + got(*j));
    const double v = j->get<double>();
    const std::string u = unit_suffix(unit);
    if (!in_range(r, v)) return error(key, describe_range(r) + u + ", got " + shortest(v) + u);
    x = v;
  }

  void optional_number(const char* key, std::optional<double>& x, const Range& r, const char* unit,
                       const char* doc) {
    const json* j = find(key);
    if (!j) return;
    if (j->is_null()) {
      x.reset();
      return;
    }
    double v = x.value_or(0.0);
    const std::size_t before = errors_.size();
    number(key, v, r, unit, doc);
    if (errors_.size() == before) x = v;
  }

  template <class I>
  void integer(const char* key, I& x, double lo, double hi, const char*) {
    const json* j = find(key);
    if (!j) return;
    if (!j->is_number()) return error(key, "must be an integer, " + got(*j));
    const double v = j->get<double>();
    if (!j->is_number_integer() && std::floor(v) != v)
      return error(key, "must be an integer, got " + shortest(v));
    if (v < lo || v > hi)
      return error(key, "must be in [" + shortest(lo) + ", " + shortest(hi) + "], got " + shortest(v));
    x = j->is_number_unsigned()  ? static_cast<I>(j->get<std::uint64_t>())
        : j->is_number_integer() ? static_cast<I>(j->get<std::int64_t>())
                                 : static_cast<I>(v);
  }

  void boolean(const char* key, bool& x, const char*) {
    const json* j = find(key);
    if (!j) return;
    if (!j->is_boolean()) return error(key, "must be true or false, " + got(*j));
    x = j->get<bool>();
  }

  void string(const char* key, std::string& x, std::size_t max_len, const char*) {
    const json* j = find(key);
    if (!j) return;
    if (!j->is_string()) return error(key, "must be a string, " + got(*j));
    const auto& s = j->get_ref<const std::string&>();
    if (s.size() > max_len)
      return error(key, "must be at most " + std::to_string(max_len) + " bytes (UTF-8), got " +
                            std::to_string(s.size()) + " bytes");
    x = s;
  }

  template <class E>
  void enumeration(const char* key, E& x, EnumNames<E> names, const char*) {
    const json* j = find(key);
    if (!j) return;
    std::string allowed;
    for (const auto& [n, e] : names) allowed += std::string(allowed.empty() ? "" : ", ") + "\"" + n + "\"";
    if (j->is_string()) {
      const auto& s = j->get_ref<const std::string&>();
      for (const auto& [n, e] : names)
        if (s == n) {
          x = e;
          return;
        }
    }
    error(key, "must be one of " + allowed + ", " + got(*j));
  }

  template <std::size_t N>
  void numbers(const char* key, std::array<double, N>& x, const Range& r, const char* unit, const char*) {
    const json* j = find(key);
    if (!j) return;
    if (!j->is_array() || j->size() != N)
      return error(key, "must be an array of " + std::to_string(N) + " numbers, " + got(*j));
    const std::string u = unit_suffix(unit);
    std::array<double, N> v{};
    bool ok = true;
    for (std::size_t i = 0; i < N; ++i) {
      const json& e = (*j)[i];
      const std::string p = child_path(key) + "/" + std::to_string(i);
      if (!e.is_number()) {
        errors_.push_back({p, "must be a number, " + got(e)});
        ok = false;
      } else if (!in_range(r, e.get<double>())) {
        errors_.push_back({p, describe_range(r) + u + ", got " + shortest(e.get<double>()) + u});
        ok = false;
      } else {
        v[i] = e.get<double>();
      }
    }
    if (ok) x = v;
  }

  template <class F>
  void object(const char* key, const char*, F&& fn) {
    const json* j = find(key);
    if (!j) return;
    if (!j->is_object()) return error(key, "must be an object, " + got(*j));
    JsonReader child(*j, child_path(key), errors_);
    fn(child);
    child.finish();
  }

  template <class T, class F>
  void list(const char* key, std::vector<T>& items, const char*, F&& fn) {
    const json* j = find(key);
    if (!j) return;
    if (!j->is_array()) return error(key, "must be an array, " + got(*j));
    if (j->size() > kMaxListItems)
      return error(key, "must have at most " + std::to_string(kMaxListItems) + " items, " + got(*j));
    std::vector<T> out;
    for (std::size_t i = 0; i < j->size(); ++i) {
      const json& e = (*j)[i];
      const std::string p = child_path(key) + "/" + std::to_string(i);
      if (!e.is_object()) {
        errors_.push_back({p, "must be an object, " + got(e)});
        continue;
      }
      T item{};
      JsonReader child(e, p, errors_);
      fn(child, item);
      child.finish();
      out.push_back(item);
    }
    items = std::move(out);
  }

 private:
  const json* find(const char* key) {
    seen_.emplace_back(key);
    auto it = obj_.find(key);
    return it == obj_.end() ? nullptr : &*it;
  }
  std::string child_path(std::string_view key) const { return path_ + "/" + escape_pointer_token(key); }
  void error(std::string_view key, std::string detail) {
    errors_.push_back({child_path(key), std::move(detail)});
  }

  const json& obj_;
  std::string path_;
  std::vector<FieldError>& errors_;
  std::vector<std::string> seen_;
};

/// Writes every field of a struct into a JSON object.
class JsonWriter {
 public:
  explicit JsonWriter(json& out) : out_(out) {}
  void number(const char* key, double& x, const Range&, const char*, const char*) { out_[key] = x; }
  void optional_number(const char* key, std::optional<double>& x, const Range&, const char*, const char*) {
    out_[key] = x ? json(*x) : json(nullptr);
  }
  template <class I>
  void integer(const char* key, I& x, double, double, const char*) {
    out_[key] = x;
  }
  void boolean(const char* key, bool& x, const char*) { out_[key] = x; }
  void string(const char* key, std::string& x, std::size_t, const char*) { out_[key] = x; }
  template <class E>
  void enumeration(const char* key, E& x, EnumNames<E> names, const char*) {
    for (const auto& [n, e] : names)
      if (e == x) out_[key] = n;
  }
  template <std::size_t N>
  void numbers(const char* key, std::array<double, N>& x, const Range&, const char*, const char*) {
    out_[key] = x;
  }
  template <class F>
  void object(const char* key, const char*, F&& fn) {
    json child = json::object();
    JsonWriter w(child);
    fn(w);
    out_[key] = std::move(child);
  }
  template <class T, class F>
  void list(const char* key, std::vector<T>& items, const char*, F&& fn) {
    json arr = json::array();
    for (T& item : items) {
      json child = json::object();
      JsonWriter w(child);
      fn(w, item);
      arr.push_back(std::move(child));
    }
    out_[key] = std::move(arr);
  }

 private:
  json& out_;
};

/// A period (or latency) that is not a whole number of control periods is an error at `pointer`.
void check_whole_periods(double seconds, double dt, const std::string& pointer, const std::string& what,
                         std::vector<FieldError>& errors) {
  const double r = seconds / dt;
  if (std::abs(r - std::round(r)) > 1e-9 * std::max(1.0, r) || (what == "period" && std::round(r) < 1))
    errors.push_back({pointer, "the " + what + " (" + shortest(seconds) +
                                   " s) must be a whole multiple of dt_control (" + shortest(dt) + " s)"});
}

/// The sensor suites and the estimator: each needs the other, and the EKF a heading.
void validate_sensors(const RunConfig& c, std::vector<FieldError>& errors) {
  using estimation::EstimatorType;
  using sim::SensorSuiteModel;
  const sim::SensorConfig& s = c.sensors;
  const bool suite = s.model != SensorSuiteModel::ideal;
  if (c.estimator.type == EstimatorType::ekf && !suite)
    errors.push_back(
        {"/sensors/model", "estimator ekf needs the imu_gnss or imu_mocap sensors, got \"ideal\""});
  if (suite && c.estimator.type == EstimatorType::none)
    errors.push_back({"/estimator/type",
                      "the imu_gnss and imu_mocap sensors measure no state the controller "
                      "can fly on without an estimator: use \"ekf\", got \"none\""});
  if (c.estimator.type == EstimatorType::ekf && !s.mag.enabled)
    errors.push_back(
        {"/sensors/mag/enabled", "estimator ekf needs a heading: the magnetometer must be enabled"});
  if (!suite) return;
  const double dt = c.dt_control;
  if (s.model == SensorSuiteModel::imu_gnss) {
    check_whole_periods(1.0 / s.gnss.rate, dt, "/sensors/gnss/rate", "period", errors);
    check_whole_periods(s.gnss.latency, dt, "/sensors/gnss/latency", "latency", errors);
  } else {
    check_whole_periods(1.0 / s.mocap.rate, dt, "/sensors/mocap/rate", "period", errors);
    check_whole_periods(s.mocap.latency, dt, "/sensors/mocap/latency", "latency", errors);
  }
  if (s.baro.enabled) check_whole_periods(1.0 / s.baro.rate, dt, "/sensors/baro/rate", "period", errors);
  if (s.mag.enabled) check_whole_periods(1.0 / s.mag.rate, dt, "/sensors/mag/rate", "period", errors);
}

/// The rotor-speed model's fields need it, and exclude the thrust model's lag.
void validate_rotors(const sim::PlantParams& p, std::vector<FieldError>& errors) {
  using sim::RotorModel;
  if (p.rotor_model == RotorModel::thrust) {
    const std::pair<const char*, double> speed_only[] = {{"rotor_tau", p.rotor_tau},
                                                         {"omega_min", p.omega_min},
                                                         {"omega_max", p.omega_max},
                                                         {"omega_rate_max", p.omega_rate_max}};
    for (const auto& [key, value] : speed_only)
      if (value != 0.0)
        errors.push_back({std::string("/plant/") + key,
                          "needs plant.rotor_model \"speed\" (the thrust model has no rotor speed), got " +
                              shortest(value)});
    return;
  }
  if (p.motor_tau != 0.0)
    errors.push_back({"/plant/motor_tau",
                      "is the thrust model's lag on thrust; with rotor_model \"speed\" the lag of Ω is "
                      "plant.rotor_tau: set motor_tau to 0, got " +
                          shortest(p.motor_tau) + " s"});
  if (p.omega_rate_max > 0.0 && p.rotor_tau == 0.0)
    errors.push_back({"/plant/omega_rate_max",
                      "needs plant.rotor_tau > 0 (a speed that follows its command at once has no rate "
                      "to limit), got " +
                          shortest(p.omega_rate_max) + " rad/s²"});
  if (p.omega_max > 0.0 && p.omega_min > p.omega_max)
    errors.push_back({"/plant/omega_min", "must be <= omega_max (" + shortest(p.omega_max) + " rad/s), got " +
                                              shortest(p.omega_min) + " rad/s"});
}

/// The air's options that need one another, and geometry the ground effect cannot take.
void validate_air(const sim::AirParams& a, std::vector<FieldError>& errors) {
  if (a.coaxial.allocator_prior && !a.coaxial.enabled)
    errors.push_back({"/plant/aero/coaxial/allocator_prior",
                      "needs plant.aero.coaxial.enabled (a prior of an interference the plant does not "
                      "have would only mislead the allocator)"});
  const double lowest = a.rotor_height - a.coaxial.spacing;
  if (a.ground_effect.enabled && !(lowest > 0.0))
    errors.push_back({"/plant/aero/rotor_height",
                      "must exceed plant.aero.coaxial.spacing (" + shortest(a.coaxial.spacing) +
                          " m) with ground_effect enabled: the lower rotors' disks would be at or below the "
                          "ground at rest (" +
                          shortest(lowest) + " m), got " + shortest(a.rotor_height) + " m"});
}

/// The flight stack's filters are discrete at the control rate: a frequency must lie below its
/// Nyquist frequency (0 switches a filter off).
void validate_stack(const RunConfig& c, std::vector<FieldError>& errors) {
  const control::FlightStackConfig& f = c.controller.stack;
  if (!f.enabled) return;
  const double nyquist = 0.5 / c.dt_control;
  for (const auto& [key, hz] :
       {std::pair{"gyro_cutoff", f.gyro_cutoff}, std::pair{"gyro_notch_freq", f.gyro_notch_freq},
        std::pair{"dterm_cutoff", f.dterm_cutoff}, std::pair{"yaw_cutoff", f.yaw_cutoff},
        std::pair{"velocity_cutoff", f.velocity_cutoff},
        std::pair{"disturbance_cutoff", f.disturbance_cutoff}})
    if (!(hz < nyquist))
      errors.push_back({std::string("/controller/stack/") + key,
                        "must be below the control rate's Nyquist frequency (" + shortest(nyquist) +
                            " Hz, dt_control " + shortest(c.dt_control) + " s), got " + shortest(hz) +
                            " Hz"});
}

}  // namespace

std::vector<FieldError> validate(const RunConfig& c) {
  std::vector<FieldError> errors;
  const double ratio = c.dt_control / c.dt_plant;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio || std::round(ratio) < 1)
    errors.push_back({"/dt_control", "must be a whole multiple of dt_plant (" + shortest(c.dt_plant) +
                                         " s), got " + shortest(c.dt_control) + " s"});
  if (c.dt_control > c.duration)
    errors.push_back({"/dt_control", "must be <= duration (" + shortest(c.duration) + " s), got " +
                                         shortest(c.dt_control) + " s"});
  constexpr double kMaxPlantSteps = 1e8;
  if (c.duration / c.dt_plant > kMaxPlantSteps)
    errors.push_back({"/duration", "duration / dt_plant must be <= " + shortest(kMaxPlantSteps) +
                                       " plant steps, got " + shortest(c.duration / c.dt_plant) + " (" +
                                       shortest(c.duration) + " s / " + shortest(c.dt_plant) + " s)"});
  // RK4 on the lag's ẋ = (u − x)/τ is stable only for dt_plant < 2.79 τ; one plant step is
  // also the shortest lag the step can resolve.
  if (c.plant.motor_tau > 0.0 && c.plant.motor_tau < c.dt_plant)
    errors.push_back({"/plant/motor_tau", "must be 0 (no lag) or at least dt_plant (" + shortest(c.dt_plant) +
                                              " s): a shorter lag is not resolved by the plant's step "
                                              "(lower dt_plant to model it), got " +
                                              shortest(c.plant.motor_tau) + " s"});
  // θ_g starts from the prior unless told otherwise: a prior whose hover gain lies outside
  // the bounds would start the projection outside its own set.
  const bool theta_g_from_prior = (c.controller.type == control::ControllerType::it2_adaptive ||
                                   c.controller.type == control::ControllerType::t1_adaptive) &&
                                  !c.controller.adaptive.cold_start;
  for (std::size_t i = 0; i < control::kAxes; ++i) {
    const auto& a = c.controller.adaptive.axes[i];
    const std::string p = std::string("/controller/") + control::kAxisNames[i];
    if (!(a.theta_g_bounds[0] < a.theta_g_bounds[1]))
      errors.push_back({p + "/theta_g_bounds", "lower bound must be < upper bound, got [" +
                                                   shortest(a.theta_g_bounds[0]) + ", " +
                                                   shortest(a.theta_g_bounds[1]) + "]"});
    if (a.theta_g_init && (*a.theta_g_init < a.theta_g_bounds[0] || *a.theta_g_init > a.theta_g_bounds[1]))
      errors.push_back(
          {p + "/theta_g_init", "must lie within theta_g_bounds, got " + shortest(*a.theta_g_init)});
    const double g0 = control::prior_theta_g(static_cast<control::Axis>(i), c.controller.prior);
    if (theta_g_from_prior && !a.theta_g_init && a.theta_g_bounds[0] < a.theta_g_bounds[1] &&
        (g0 < a.theta_g_bounds[0] || g0 > a.theta_g_bounds[1])) {
      static constexpr std::array<const char*, control::kAxes> kPriorField{"", "", "mass", "Ix", "Iy", "Iz"};
      static constexpr std::array<const char*, control::kAxes> kImplied{"g",    "g",    "1/mass",
                                                                        "1/Ix", "1/Iy", "1/Iz"};
      const std::string axis = std::string("controller.") + control::kAxisNames[i];
      const std::string field =
          kPriorField[i][0] ? std::string("/controller/prior/") + kPriorField[i] : p + "/theta_g_bounds";
      errors.push_back({field, std::string("the prior's ") + kImplied[i] + " = " + shortest(g0) +
                                   " is θ_g's initial value and must lie within " + axis +
                                   ".theta_g_bounds [" + shortest(a.theta_g_bounds[0]) + ", " +
                                   shortest(a.theta_g_bounds[1]) + "]: change it, widen the bounds or set " +
                                   axis + ".theta_g_init"});
    }
    if (std::abs(a.theta_f_init) > a.theta_f_bound)
      errors.push_back({p + "/theta_f_init", "must satisfy |theta_f_init| <= theta_f_bound (" +
                                                 shortest(a.theta_f_bound) + "), got " +
                                                 shortest(a.theta_f_init)});
  }
  validate_sensors(c, errors);
  validate_rotors(c.plant, errors);
  validate_air(c.plant.air, errors);
  validate_stack(c, errors);
  validate_power(c, errors);
  if (c.fdi.enabled && c.estimator.type != estimation::EstimatorType::ekf)
    errors.push_back({"/fdi/enabled",
                      "fault detection reads the IMU's rates through the estimator: it needs estimator "
                      "type \"ekf\" (and an imu_gnss or imu_mocap sensors model), got \"none\""});
  if (c.fdi.enabled && !(c.fdi.bandwidth * c.dt_control < 1.0))
    errors.push_back({"/fdi/bandwidth", "bandwidth × dt_control must be < 1 (dt_control " +
                                            shortest(c.dt_control) + " s), got " + shortest(c.fdi.bandwidth) +
                                            " rad/s"});
  if (c.reference.type == sim::ReferenceType::waypoints) {
    double prev = 0.0;
    for (std::size_t i = 0; i < c.reference.waypoints.size(); ++i) {
      const double t = c.reference.waypoints[i].t;
      if (!(t > prev))
        errors.push_back(
            {"/reference/waypoints/" + std::to_string(i) + "/t",
             "must be after the previous waypoint (" + shortest(prev) + " s), got " + shortest(t) + " s"});
      prev = std::max(prev, t);
    }
  }
  return errors;
}

ParseResult parse_run_config(const json& doc) {
  ParseResult result;
  if (!doc.is_object()) {
    result.errors.push_back({"", "the run config must be a JSON object, " + got(doc)});
    return result;
  }
  std::string scenario = RunConfig{}.scenario;
  if (auto it = doc.find("scenario"); it != doc.end()) {
    if (!it->is_string()) {
      result.errors.push_back({"/scenario", "must be a string, " + got(*it)});
      return result;
    }
    scenario = it->get<std::string>();
  }
  std::optional<RunConfig> base = preset(scenario);
  if (!base) {
    std::string names;
    for (const auto& p : preset_list())
      names += std::string(names.empty() ? "" : ", ") + "\"" + p.name + "\"";
    result.errors.push_back({"/scenario", "must be one of " + names + ", " + got(json(scenario))});
    return result;
  }
  RunConfig config = *base;
  JsonReader reader(doc, "", result.errors);
  std::string ignored;
  reader.string("scenario", ignored, 200, "");
  describe_run(reader, config);
  reader.finish();
  if (!result.errors.empty()) return result;
  result.errors = validate(config);
  if (result.errors.empty()) result.config = std::move(config);
  return result;
}

ParseResult parse_run_config_text(std::string_view text, int max_depth) {
  ParseResult result;
  json doc;
  if (auto err = parse_json_text(text, max_depth, doc)) {
    result.errors.push_back(*err);
    return result;
  }
  return parse_run_config(doc);
}

json to_json(const RunConfig& config) {
  RunConfig c = config;  // the visitor takes mutable references; the writer only reads them
  json out = json::object();
  JsonWriter w(out);
  w.string("scenario", c.scenario, 0, "");
  describe_run(w, c);
  return out;
}

std::optional<FieldError> apply_override(json& doc, std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0)
    return FieldError{"", "--set takes key.path=value, got \"" + std::string(assignment) + "\""};
  const std::string_view path = assignment.substr(0, eq);
  const std::string_view text = assignment.substr(eq + 1);
  json value;
  std::optional<FieldError> value_error = parse_json_text(text, 32, value);
  // JSON with a repeated key is a mistake in JSON, not a string: named below, under the path.
  const bool duplicate = value_error && !value_error->pointer.empty();
  if (value_error && !duplicate) value = std::string(text);
  json* node = &doc;
  std::string pointer;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    const std::string key(
        path.substr(start, dot == std::string_view::npos ? std::string_view::npos : dot - start));
    if (key.empty())
      return FieldError{pointer, "--set path has an empty component: \"" + std::string(path) + "\""};
    if (!node->is_object()) return FieldError{pointer, "--set path goes through a non-object"};
    pointer += "/" + escape_pointer_token(key);
    if (dot == std::string_view::npos) {
      if (duplicate) return FieldError{pointer + value_error->pointer, value_error->detail};
      (*node)[key] = std::move(value);
      return std::nullopt;
    }
    json& next = (*node)[key];
    if (next.is_null()) next = json::object();
    node = &next;
    start = dot + 1;
  }
}

}  // namespace octosim::config
