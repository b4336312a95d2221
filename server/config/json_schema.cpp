#include "config/json_schema.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "config/fields.hpp"
#include "config/presets.hpp"

namespace octosim::config {

using nlohmann::json;

namespace {

std::string describe(const char* doc, const char* unit) {
  std::string d = doc ? doc : "";
  if (unit && *unit) d += std::string(d.empty() ? "" : " ") + "[" + unit + "]";
  return d;
}

void add_range(json& s, const Range& r) {
  if (std::isfinite(r.lo)) s[r.lo_open ? "exclusiveMinimum" : "minimum"] = r.lo;
  if (std::isfinite(r.hi)) s[r.hi_open ? "exclusiveMaximum" : "maximum"] = r.hi;
}

json object_schema(const char* doc) {
  json s = {{"type", "object"}, {"additionalProperties", false}, {"properties", json::object()}};
  if (doc && *doc) s["description"] = doc;
  return s;
}

/// Writes the schema of each visited field into `schema["properties"]`.
class SchemaWriter {
 public:
  explicit SchemaWriter(json& schema) : props_(schema["properties"]) {}

  void number(const char* key, double& x, const Range& r, const char* unit, const char* doc) {
    json s = {{"type", "number"}, {"default", x}};
    add_range(s, r);
    set(key, std::move(s), doc, unit);
  }
  void optional_number(const char* key, std::optional<double>& x, const Range& r, const char* unit,
                       const char* doc) {
    json s = {{"type", json::array({"number", "null"})}, {"default", x ? json(*x) : json(nullptr)}};
    add_range(s, r);
    set(key, std::move(s), doc, unit);
  }
  template <class I>
  void integer(const char* key, I& x, double lo, double hi, const char* doc) {
    json s = {{"type", "integer"}, {"default", x}, {"minimum", lo}, {"maximum", hi}};
    set(key, std::move(s), doc, "");
  }
  void boolean(const char* key, bool& x, const char* doc) {
    set(key, {{"type", "boolean"}, {"default", x}}, doc, "");
  }
  void string(const char* key, std::string& x, std::size_t max_len, const char* doc) {
    json s = {{"type", "string"}, {"default", x}};
    if (max_len > 0) s["maxLength"] = max_len;
    set(key, std::move(s), doc, "");
  }
  template <class E>
  void enumeration(const char* key, E& x, EnumNames<E> names, const char* doc) {
    json list = json::array();
    json def;
    for (const auto& [n, e] : names) {
      list.push_back(n);
      if (e == x) def = n;
    }
    json s = {{"type", "string"}, {"enum", list}};
    if (!def.is_null()) s["default"] = def;
    set(key, std::move(s), doc, "");
  }
  template <std::size_t N>
  void numbers(const char* key, std::array<double, N>& x, const Range& r, const char* unit, const char* doc) {
    json item = {{"type", "number"}};
    add_range(item, r);
    json s = {{"type", "array"}, {"items", item}, {"minItems", N}, {"maxItems", N}, {"default", x}};
    set(key, std::move(s), doc, unit);
  }
  template <class F>
  void object(const char* key, const char* doc, F&& fn) {
    json s = object_schema(doc);
    SchemaWriter w(s);
    fn(w);
    props_[key] = std::move(s);
  }
  template <class T, class F>
  void list(const char* key, std::vector<T>& items, const char* doc, F&& fn) {
    (void)items;
    json item = object_schema("");
    item.erase("description");
    T sample{};
    SchemaWriter w(item);
    fn(w, sample);
    json s = {{"type", "array"}, {"maxItems", kMaxListItems}, {"items", item}};
    set(key, std::move(s), doc, "");
  }

 private:
  void set(const char* key, json s, const char* doc, const char* unit) {
    const std::string d = describe(doc, unit);
    if (!d.empty()) s["description"] = d;
    props_[key] = std::move(s);
  }
  json& props_;
};

}  // namespace

json run_config_schema() {
  RunConfig c;
  json schema = object_schema("");
  schema["$schema"] = "https://json-schema.org/draft/2020-12/schema";
  schema["title"] = "octosim run config";
  schema["description"] =
      "Every field is optional: the preset named by `scenario` fills the rest (the defaults shown are those "
      "of "
      "paper_nominal). Unknown fields are errors.";
  json names = json::array();
  for (const auto& p : preset_list()) names.push_back(p.name);
  schema["properties"]["scenario"] = {{"type", "string"},
                                      {"enum", names},
                                      {"default", c.scenario},
                                      {"description", "the preset that fills every field not given"}};
  SchemaWriter w(schema);
  describe_run(w, c);
  // The reference's fields depend on its type: one alternative per type (the type may be left
  // out, when the scenario's reference already has it).
  json variants = json::array();
  using sim::ReferenceType;
  for (ReferenceType t : {ReferenceType::steps, ReferenceType::hover, ReferenceType::helix,
                          ReferenceType::figure8, ReferenceType::waypoints}) {
    sim::ReferenceConfig r = c.reference;
    r.type = t;
    json s = object_schema("");
    s.erase("description");
    SchemaWriter rw(s);
    describe_reference(rw, r);
    // This alternative's type is its own name (the enumeration's default, since r.type == t).
    json& type = s["properties"]["type"];
    type["enum"] = json::array({type["default"]});
    type.erase("default");
    variants.push_back(std::move(s));
  }
  json& ref = schema["properties"]["reference"];
  ref.erase("properties");
  ref.erase("additionalProperties");
  ref.erase("type");
  ref["anyOf"] = std::move(variants);
  return schema;
}

}  // namespace octosim::config
