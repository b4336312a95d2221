#include "export/foxglove_schemas.hpp"

#include <stdexcept>

#include "export/foxglove_messages.hpp"

namespace octosim::export_ {

namespace {

using ojson = nlohmann::ordered_json;

// ---- The foxglove.* JSON schemas, built from their parts ----

ojson number() {
  return {{"type", "number"}};
}
ojson object(const char* title, ojson properties, std::vector<std::string> required) {
  return schema_object(title, std::move(properties), std::move(required));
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

}  // namespace

ojson schema_object(const char* title, ojson properties, std::vector<std::string> required) {
  ojson o;
  if (title) o["title"] = title;
  o["type"] = "object";
  o["properties"] = std::move(properties);
  o["required"] = std::move(required);
  return o;
}

std::string foxglove_schema(std::string_view name) {
  if (name == "foxglove.FrameTransforms") return frame_transforms_schema().dump();
  if (name == "foxglove.SceneUpdate") return scene_update_schema().dump();
  if (name == "foxglove.Log") return log_schema().dump();
  throw std::invalid_argument("no schema " + std::string(name));
}

}  // namespace octosim::export_
