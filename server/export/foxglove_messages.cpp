#include "export/foxglove_messages.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>

#include "engine/telemetry.hpp"
#include "sim/coaxial_x_effectiveness.hpp"

namespace octosim::export_ {

namespace {

using ojson = nlohmann::ordered_json;

// ---- The foxglove.* JSON schemas, built from their parts ----

ojson number() {
  return {{"type", "number"}};
}
ojson object(const char* title, ojson properties, std::vector<std::string> required) {
  ojson o;
  if (title) o["title"] = title;
  o["type"] = "object";
  o["properties"] = std::move(properties);
  o["required"] = std::move(required);
  return o;
}
ojson array_of(ojson items) {
  return {{"type", "array"}, {"items", std::move(items)}};
}
ojson time_schema() {
  return {{"type", "object"},
          {"title", "time"},
          {"properties",
           {{"sec", {{"type", "integer"}, {"minimum", 0}}},
            {"nsec", {{"type", "integer"}, {"minimum", 0}, {"maximum", 999999999}}}}}};
}
ojson duration_schema() {
  return {{"type", "object"},
          {"title", "duration"},
          {"properties",
           {{"sec", {{"type", "integer"}}},
            {"nsec", {{"type", "integer"}, {"minimum", 0}, {"maximum", 999999999}}}}}};
}
ojson enumeration(const char* title, const std::vector<std::string>& names) {
  ojson one_of = ojson::array();
  for (std::size_t i = 0; i < names.size(); ++i) one_of.push_back({{"title", names[i]}, {"const", i}});
  return {{"title", title}, {"oneOf", one_of}};
}
ojson xyz(const char* title) {
  return object(title, {{"x", number()}, {"y", number()}, {"z", number()}}, {"x", "y", "z"});
}
ojson quaternion() {
  return object("foxglove.Quaternion", {{"x", number()}, {"y", number()}, {"z", number()}, {"w", number()}},
                {"x", "y", "z", "w"});
}
ojson color() {
  return object("foxglove.Color", {{"r", number()}, {"g", number()}, {"b", number()}, {"a", number()}},
                {"r", "g", "b", "a"});
}
ojson pose() {
  return object("foxglove.Pose", {{"position", xyz("foxglove.Vector3")}, {"orientation", quaternion()}},
                {"position", "orientation"});
}
ojson index_array() {
  return array_of({{"type", "integer"}, {"minimum", 0}});
}

ojson frame_transforms_schema() {
  ojson transform = object("foxglove.FrameTransform",
                           {{"timestamp", time_schema()},
                            {"parent_frame_id", {{"type", "string"}}},
                            {"child_frame_id", {{"type", "string"}}},
                            {"translation", xyz("foxglove.Vector3")},
                            {"rotation", quaternion()}},
                           {"timestamp", "parent_frame_id", "child_frame_id", "translation", "rotation"});
  return object("foxglove.FrameTransforms", {{"transforms", array_of(transform)}}, {"transforms"});
}

ojson scene_update_schema() {
  const ojson str = {{"type", "string"}};
  const ojson boolean = {{"type", "boolean"}};
  ojson deletion = object("foxglove.SceneEntityDeletion",
                          {{"timestamp", time_schema()},
                           {"type", enumeration("foxglove.SceneEntityDeletionType", {"MATCHING_ID", "ALL"})},
                           {"id", str}},
                          {"timestamp", "type", "id"});
  ojson arrow = object("foxglove.ArrowPrimitive",
                       {{"pose", pose()},
                        {"shaft_length", number()},
                        {"shaft_diameter", number()},
                        {"head_length", number()},
                        {"head_diameter", number()},
                        {"color", color()}},
                       {"pose", "shaft_length", "shaft_diameter", "head_length", "head_diameter", "color"});
  auto sized = [&](const char* title) {
    return object(title, {{"pose", pose()}, {"size", xyz("foxglove.Vector3")}, {"color", color()}},
                  {"pose", "size", "color"});
  };
  ojson cylinder = object("foxglove.CylinderPrimitive",
                          {{"pose", pose()},
                           {"size", xyz("foxglove.Vector3")},
                           {"bottom_scale", number()},
                           {"top_scale", number()},
                           {"color", color()}},
                          {"pose", "size", "bottom_scale", "top_scale", "color"});
  ojson line =
      object("foxglove.LinePrimitive",
             {{"type", enumeration("foxglove.LineType", {"LINE_STRIP", "LINE_LOOP", "LINE_LIST"})},
              {"pose", pose()},
              {"thickness", number()},
              {"scale_invariant", boolean},
              {"points", array_of(xyz("foxglove.Point3"))},
              {"color", color()},
              {"colors", array_of(color())},
              {"indices", index_array()}},
             {"type", "pose", "thickness", "scale_invariant", "points", "color", "colors", "indices"});
  ojson triangles = object("foxglove.TriangleListPrimitive",
                           {{"pose", pose()},
                            {"points", array_of(xyz("foxglove.Point3"))},
                            {"color", color()},
                            {"colors", array_of(color())},
                            {"indices", index_array()}},
                           {"pose", "points", "color", "colors", "indices"});
  ojson text = object("foxglove.TextPrimitive",
                      {{"pose", pose()},
                       {"billboard", boolean},
                       {"font_size", number()},
                       {"scale_invariant", boolean},
                       {"color", color()},
                       {"text", str}},
                      {"pose", "billboard", "font_size", "scale_invariant", "color", "text"});
  ojson model = object("foxglove.ModelPrimitive",
                       {{"pose", pose()},
                        {"scale", xyz("foxglove.Vector3")},
                        {"color", color()},
                        {"override_color", boolean},
                        {"url", str},
                        {"media_type", str},
                        {"data", {{"type", "string"}, {"contentEncoding", "base64"}}}},
                       {"pose", "scale", "color", "override_color", "url", "media_type", "data"});
  ojson kv = object("foxglove.KeyValuePair", {{"key", str}, {"value", str}}, {"key", "value"});
  ojson entity = object("foxglove.SceneEntity",
                        {{"timestamp", time_schema()},
                         {"frame_id", str},
                         {"id", str},
                         {"lifetime", duration_schema()},
                         {"frame_locked", boolean},
                         {"metadata", array_of(kv)},
                         {"arrows", array_of(arrow)},
                         {"cubes", array_of(sized("foxglove.CubePrimitive"))},
                         {"spheres", array_of(sized("foxglove.SpherePrimitive"))},
                         {"cylinders", array_of(cylinder)},
                         {"lines", array_of(line)},
                         {"triangles", array_of(triangles)},
                         {"texts", array_of(text)},
                         {"models", array_of(model)}},
                        {"timestamp", "frame_id", "id", "lifetime", "frame_locked", "metadata", "arrows",
                         "cubes", "spheres", "cylinders", "lines", "triangles", "texts", "models"});
  return object("foxglove.SceneUpdate", {{"deletions", array_of(deletion)}, {"entities", array_of(entity)}},
                {"deletions", "entities"});
}

ojson log_schema() {
  return object(
      "foxglove.Log",
      {{"timestamp", time_schema()},
       {"level", enumeration("foxglove.LogLevel", {"UNKNOWN", "DEBUG", "INFO", "WARNING", "ERROR", "FATAL"})},
       {"message", {{"type", "string"}}},
       {"name", {{"type", "string"}}},
       {"file", {{"type", "string"}}},
       {"line", {{"type", "integer"}, {"minimum", 0}}}},
      {"timestamp", "level", "message", "name", "file", "line"});
}

const std::string kWorld = "world";

// ---- Writing JSON text fast: one message a row per topic ----

void num(std::string& out, double v) {
  if (!std::isfinite(v)) {
    out += "null";
    return;
  }
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}
void time_json(std::string& out, std::uint64_t ns) {
  out += "{\"sec\":";
  out += std::to_string(ns / 1'000'000'000u);
  out += ",\"nsec\":";
  out += std::to_string(ns % 1'000'000'000u);
  out += '}';
}
void vec3(std::string& out, double x, double y, double z) {
  out += "{\"x\":";
  num(out, x);
  out += ",\"y\":";
  num(out, y);
  out += ",\"z\":";
  num(out, z);
  out += '}';
}
void quat(std::string& out, const std::array<double, 4>& q) {
  out += "{\"x\":";
  num(out, q[0]);
  out += ",\"y\":";
  num(out, q[1]);
  out += ",\"z\":";
  num(out, q[2]);
  out += ",\"w\":";
  num(out, q[3]);
  out += '}';
}
void rgba(std::string& out, double r, double g, double b, double a) {
  out += "{\"r\":";
  num(out, r);
  out += ",\"g\":";
  num(out, g);
  out += ",\"b\":";
  num(out, b);
  out += ",\"a\":";
  num(out, a);
  out += '}';
}
void pose_json(std::string& out, double x, double y, double z, const std::array<double, 4>& q) {
  out += "{\"position\":";
  vec3(out, x, y, z);
  out += ",\"orientation\":";
  quat(out, q);
  out += '}';
}
void json_string(std::string& out, std::string_view s) {
  out += nlohmann::json(s).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

constexpr std::array<double, 4> kIdentity{0, 0, 0, 1};

/// The rotation of Z-Y-X Euler angles, R = Rz(ψ) Ry(θ) Rx(φ), as a quaternion (x, y, z, w).
std::array<double, 4> euler_zyx_quaternion(double phi, double theta, double psi) {
  const double cr = std::cos(phi / 2), sr = std::sin(phi / 2);
  const double cp = std::cos(theta / 2), sp = std::sin(theta / 2);
  const double cy = std::cos(psi / 2), sy = std::sin(psi / 2);
  return {sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy,
          cr * cp * cy + sr * sp * sy};
}
std::array<double, 4> yaw_quaternion(double yaw) {
  return {0, 0, std::sin(yaw / 2), std::cos(yaw / 2)};
}

// The pair on an arm: the first rotor of each pair above the arm, the second below.
constexpr double kRotorHeight = 0.03;    // [m] above/below the arm
constexpr double kRotorDiameter = 0.2;   // [m] drawn
constexpr double kPathThickness = 0.02;  // [m]

struct GroupDef {
  Topic topic;
  const char* name;
  const char* schema_name;
  const char* title;
  std::vector<std::string_view> groups;  // column groups of engine/telemetry.cpp's table
};

const std::vector<GroupDef>& group_defs() {
  static const std::vector<GroupDef> defs{
      {Topic::state,
       "/state",
       "octosim.State",
       "The plant state",
       {"position", "velocity", "attitude", "angular_rate"}},
      {Topic::reference, "/reference", "octosim.Reference", "The references", {"reference"}},
      {Topic::thrusts, "/thrusts", "octosim.Thrusts", "The rotor thrusts as applied", {"thrust"}},
      {Topic::disturbance, "/disturbance", "octosim.Disturbance", "The disturbances", {"disturbance"}},
      {Topic::plant, "/plant", "octosim.Plant", "The plant parameters in force", {"plant"}},
      {Topic::controller,
       "/controller",
       "octosim.Controller",
       "The controller's commands and, for the adaptive ones, its sliding variables, estimates and "
       "the type-reduced intervals [y_l, y_r] behind them",
       {"control", "sliding", "estimate", "estimate_interval"}},
      {Topic::navigation,
       "/navigation",
       "octosim.Navigation",
       "What the flight controller measured and estimated: the sensors' readings, the EKF's state, its "
       "covariance diagonal and the NEES (runs with an estimator)",
       {"measurement", "estimated_state", "covariance"}},
  };
  return defs;
}

}  // namespace

std::string foxglove_schema(std::string_view name) {
  if (name == "foxglove.FrameTransforms") return frame_transforms_schema().dump();
  if (name == "foxglove.SceneUpdate") return scene_update_schema().dump();
  if (name == "foxglove.Log") return log_schema().dump();
  throw std::invalid_argument("no schema " + std::string(name));
}

FoxgloveMessages::FoxgloveMessages(const std::vector<std::string>& columns, const sim::PlantParams& plant,
                                   std::string frame_prefix)
    : columns_(columns), plant_(plant), base_frame_(frame_prefix + "base_link"), frame_prefix_(frame_prefix) {
  auto index = [&](std::string_view n) {
    const auto it = std::find(columns_.begin(), columns_.end(), n);
    if (it == columns_.end()) throw std::invalid_argument("telemetry has no column " + std::string(n));
    return static_cast<int>(it - columns_.begin());
  };
  i_t_ = index("t");
  i_x_ = index("x");
  i_y_ = index("y");
  i_z_ = index("z");
  i_phi_ = index("phi");
  i_theta_ = index("theta");
  i_psi_ = index("psi");
  i_xd_ = index("x_d");
  i_yd_ = index("y_d");
  i_zd_ = index("z_d");
  i_f1_ = index("F1");
  for (int j = 1; j < 8; ++j) index("F" + std::to_string(j + 1));  // all eight, in order
  if (index("F8") != i_f1_ + 7) throw std::invalid_argument("F1..F8 must be consecutive columns");

  topics_.push_back(
      {Topic::tf, "/tf", "foxglove.FrameTransforms", foxglove_schema("foxglove.FrameTransforms")});
  topics_.push_back(
      {Topic::scene, "/scene", "foxglove.SceneUpdate", foxglove_schema("foxglove.SceneUpdate")});

  std::vector<engine::TelemetryColumn> table(engine::telemetry_column_table().begin(),
                                             engine::telemetry_column_table().end());
  table.insert(table.end(), engine::navigation_column_table().begin(),
               engine::navigation_column_table().end());
  for (const GroupDef& d : group_defs()) {
    Group g{d.topic, {i_t_}};
    ojson props = {{"t", {{"type", "number"}, {"description", "simulated time [s]"}}}};
    std::vector<std::string> required{"t"};
    for (const auto& col : table) {
      if (std::find(d.groups.begin(), d.groups.end(), col.group) == d.groups.end()) continue;
      const auto it = std::find(columns_.begin(), columns_.end(), col.name);
      if (it == columns_.end()) continue;  // an estimate column this run does not have
      g.columns.push_back(static_cast<int>(it - columns_.begin()));
      props[std::string(col.name)] = {
          {"type", {"number", "null"}},
          {"description", std::string(col.description) + " [" + std::string(col.unit) + "]"}};
      required.emplace_back(col.name);
    }
    if (d.topic == Topic::navigation && g.columns.size() == 1) continue;  // a run without an estimator
    ojson schema = object(d.schema_name, props, required);
    schema["description"] = d.title;
    schema["additionalProperties"] = false;
    topics_.push_back({d.topic, d.name, d.schema_name, schema.dump()});
    groups_.push_back(std::move(g));
  }
  topics_.push_back({Topic::events, "/events", "foxglove.Log", foxglove_schema("foxglove.Log")});
  ojson metrics = object(
      "octosim.Metrics",
      {{"run", {{"type", "object"}, {"description", "id, name, scenario, controller and status of the run"}}},
       {"metrics",
        {{"type", {"object", "null"}},
         {"description", "the run's metrics (README: Metrics), null when it has none"}}}},
      {"run", "metrics"});
  topics_.push_back({Topic::metrics, "/metrics", "octosim.Metrics", metrics.dump()});
}

std::string FoxgloveMessages::transforms(std::span<const double> row, std::uint64_t time_ns,
                                         bool with_rotors) const {
  std::string out;
  out.reserve(with_rotors ? 2400 : 260);
  auto transform = [&](const std::string& parent, const std::string& child, double x, double y, double z,
                       const std::array<double, 4>& q) {
    out += "{\"timestamp\":";
    time_json(out, time_ns);
    out += ",\"parent_frame_id\":\"";
    out += parent;
    out += "\",\"child_frame_id\":\"";
    out += child;
    out += "\",\"translation\":";
    vec3(out, x, y, z);
    out += ",\"rotation\":";
    quat(out, q);
    out += '}';
  };
  out += "{\"transforms\":[";
  transform(kWorld, base_frame_, row[i_x_], row[i_y_], row[i_z_],
            euler_zyx_quaternion(row[i_phi_], row[i_theta_], row[i_psi_]));
  if (with_rotors) {
    const auto geometry = sim::coaxial_x_geometry(plant_.arm);
    for (std::size_t j = 0; j < geometry.size(); ++j) {
      out += ',';
      const double z = j % 2 == 0 ? kRotorHeight : -kRotorHeight;
      transform(base_frame_, frame_prefix_ + "rotor_" + std::to_string(j + 1), geometry[j].x, geometry[j].y,
                z, kIdentity);
    }
  }
  out += "]}";
  return out;
}

std::string FoxgloveMessages::scene(std::span<const double> row, std::uint64_t time_ns) {
  std::string out;
  out.reserve(4096 + 60 * (flown_.size() + reference_.size()));
  auto entity_head = [&](const std::string& frame, const std::string& id, bool frame_locked) {
    out += "{\"timestamp\":";
    time_json(out, time_ns);
    out += ",\"frame_id\":\"";
    out += frame;
    out += "\",\"id\":";
    json_string(out, id);
    out += ",\"lifetime\":{\"sec\":0,\"nsec\":0},\"frame_locked\":";
    out += frame_locked ? "true" : "false";
    out += ",\"metadata\":[],\"arrows\":[]";
  };
  auto entity_tail = [&](bool spheres_cylinders_done) {
    if (!spheres_cylinders_done) out += ",\"spheres\":[],\"cylinders\":[]";
    out += ",\"triangles\":[],\"texts\":[],\"models\":[]}";
  };

  out += "{\"deletions\":[],\"entities\":[";
  // The vehicle, in base_link: a body, four arms, eight rotors coloured by thrust.
  entity_head(base_frame_, "vehicle", true);
  out += ",\"cubes\":[";
  out += "{\"pose\":";
  pose_json(out, 0, 0, 0, kIdentity);
  out += ",\"size\":";
  vec3(out, 0.12, 0.12, 0.05);
  out += ",\"color\":";
  rgba(out, 0.3, 0.3, 0.35, 1);
  out += '}';
  const auto geometry = sim::coaxial_x_geometry(plant_.arm);
  for (std::size_t j = 0; j < geometry.size(); j += 2) {
    const double x = geometry[j].x, y = geometry[j].y;
    out += ",{\"pose\":";
    pose_json(out, x / 2, y / 2, 0, yaw_quaternion(std::atan2(y, x)));
    out += ",\"size\":";
    vec3(out, plant_.arm, 0.02, 0.015);
    out += ",\"color\":";
    rgba(out, 0.2, 0.2, 0.2, 1);
    out += '}';
  }
  out += "],\"spheres\":[],\"cylinders\":[";
  for (std::size_t j = 0; j < geometry.size(); ++j) {
    if (j) out += ',';
    const double f = std::clamp(row[static_cast<std::size_t>(i_f1_) + j] / plant_.thrust_max, 0.0, 1.0);
    out += "{\"pose\":";
    pose_json(out, geometry[j].x, geometry[j].y, j % 2 == 0 ? kRotorHeight : -kRotorHeight, kIdentity);
    out += ",\"size\":";
    vec3(out, kRotorDiameter, kRotorDiameter, 0.01);
    out += ",\"bottom_scale\":1,\"top_scale\":1,\"color\":";
    rgba(out, std::isfinite(f) ? f : 0, 0.2, std::isfinite(f) ? 1 - f : 0, 0.8);
    out += '}';
  }
  out += "],\"lines\":[]";
  entity_tail(true);

  // The paths since the last update, in world: each update adds its piece under its own id.
  auto path = [&](const char* id, const std::vector<std::array<double, 3>>& points, double r, double g,
                  double b) {
    if (points.size() < 2) return;
    out += ',';
    entity_head(kWorld, std::string(id) + "/" + std::to_string(scene_count_), false);
    out += ",\"cubes\":[],\"spheres\":[],\"cylinders\":[],\"lines\":[{\"type\":0,\"pose\":";
    pose_json(out, 0, 0, 0, kIdentity);
    out += ",\"thickness\":";
    num(out, kPathThickness);
    out += ",\"scale_invariant\":false,\"points\":[";
    for (std::size_t k = 0; k < points.size(); ++k) {
      if (k) out += ',';
      vec3(out, points[k][0], points[k][1], points[k][2]);
    }
    out += "],\"color\":";
    rgba(out, r, g, b, 1);
    out += ",\"colors\":[],\"indices\":[]}]";
    entity_tail(true);
  };
  path("flown_path", flown_, 1.0, 0.55, 0.0);
  path("reference_path", reference_, 0.1, 0.7, 0.2);
  out += "]}";
  ++scene_count_;
  return out;
}

void FoxgloveMessages::row(std::span<const double> row, std::uint64_t time_ns, const Emit& emit) {
  const double t = row[static_cast<std::size_t>(i_t_)];
  const bool pose_ok = std::isfinite(row[i_x_]) && std::isfinite(row[i_y_]) && std::isfinite(row[i_z_]) &&
                       std::isfinite(row[i_phi_]) && std::isfinite(row[i_theta_]) &&
                       std::isfinite(row[i_psi_]);
  const bool scene_due = t >= next_scene_t_;
  if (pose_ok && t >= next_path_t_) {
    flown_.push_back({row[i_x_], row[i_y_], row[i_z_]});
    reference_.push_back({row[i_xd_], row[i_yd_], row[i_zd_]});
    next_path_t_ = t + kPathPointPeriod * (1 - 1e-9);
  }
  if (pose_ok) emit(Topic::tf, transforms(row, time_ns, scene_due));
  if (pose_ok && scene_due) {
    emit(Topic::scene, scene(row, time_ns));
    // The next piece starts where this one ended, so the pieces join.
    if (!flown_.empty()) flown_.erase(flown_.begin(), flown_.end() - 1);
    if (!reference_.empty()) reference_.erase(reference_.begin(), reference_.end() - 1);
    next_scene_t_ = t + kScenePeriod * (1 - 1e-9);
  }
  std::string out;
  for (const Group& g : groups_) {
    out.clear();
    out += '{';
    for (std::size_t k = 0; k < g.columns.size(); ++k) {
      if (k) out += ',';
      out += '"';
      out += columns_[static_cast<std::size_t>(g.columns[k])];
      out += "\":";
      num(out, row[static_cast<std::size_t>(g.columns[k])]);
    }
    out += '}';
    emit(g.topic, out);
  }
}

std::string FoxgloveMessages::event(const RunEvent& e, std::uint64_t time_ns) const {
  std::string out = "{\"timestamp\":";
  time_json(out, time_ns);
  out += ",\"level\":";
  out += e.kind == "fault" || e.kind == "fault_detected" ? "3" : "2";  // WARNING, INFO
  out += ",\"message\":";
  json_string(out, e.detail);
  out += ",\"name\":";
  json_string(out, e.kind);
  out += ",\"file\":\"\",\"line\":0}";
  return out;
}

std::string FoxgloveMessages::metrics(const nlohmann::json& run, const nlohmann::json& metrics) const {
  return nlohmann::json{{"run", run}, {"metrics", metrics}}.dump(-1, ' ', false,
                                                                 nlohmann::json::error_handler_t::replace);
}

}  // namespace octosim::export_
