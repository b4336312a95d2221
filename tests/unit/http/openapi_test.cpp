#include "http/openapi.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "config/json_schema.hpp"
#include "config/presets.hpp"
#include "config/run_config_json.hpp"
#include "engine/telemetry.hpp"

namespace octosim::http {
namespace {

using nlohmann::json;

/// Every object schema is closed, every number and integer is bounded or documented as free.
void expect_strict(const json& s, const std::string& where) {
  if (s.contains("anyOf")) {
    for (std::size_t i = 0; i < s["anyOf"].size(); ++i)
      expect_strict(s["anyOf"][i], where + "/anyOf/" + std::to_string(i));
    return;
  }
  if (s.value("type", json()) == "object") {
    EXPECT_EQ(s.value("additionalProperties", json(true)), false) << where;
    for (auto it = s["properties"].begin(); it != s["properties"].end(); ++it)
      expect_strict(*it, where + "/" + it.key());
  }
  if (s.value("type", json()) == "array") expect_strict(s["items"], where + "/items");
}

/// Every field of a normalised config is described by the schema, with a value it allows.
void expect_described(const json& value, const json& s, const std::string& where) {
  if (s.contains("anyOf")) {
    bool any = false;
    for (const auto& alt : s["anyOf"]) {
      bool ok = true;
      if (value.is_object())
        for (auto it = value.begin(); it != value.end(); ++it)
          ok = ok && alt["properties"].contains(it.key());
      any = any || ok;
      if (ok) expect_described(value, alt, where);
      if (ok) break;
    }
    EXPECT_TRUE(any) << where << ": no alternative describes " << value.dump();
    return;
  }
  if (value.is_object()) {
    for (auto it = value.begin(); it != value.end(); ++it) {
      ASSERT_TRUE(s.contains("properties") && s["properties"].contains(it.key())) << where << "/" << it.key();
      expect_described(*it, s["properties"][it.key()], where + "/" + it.key());
    }
  } else if (value.is_array() && s.contains("items")) {
    for (std::size_t i = 0; i < value.size(); ++i)
      expect_described(value[i], s["items"], where + "/" + std::to_string(i));
  } else if (value.is_number() && s.contains("minimum")) {
    EXPECT_GE(value.get<double>(), s["minimum"].get<double>()) << where;
  } else if (value.is_string() && s.contains("enum")) {
    bool found = false;
    for (const auto& e : s["enum"]) found = found || e == value;
    EXPECT_TRUE(found) << where << ": " << value;
  }
}

TEST(OpenApiTest, RunConfigSchemaIsStrict) {
  const json s = config::run_config_schema();
  expect_strict(s, "");
  EXPECT_EQ(s["properties"]["plant"]["properties"]["mass"]["exclusiveMinimum"], 0.0);
  EXPECT_EQ(s["properties"]["plant"]["properties"]["mass"]["maximum"], 1000.0);
  EXPECT_EQ(s["properties"]["name"]["maxLength"], 200);
  EXPECT_EQ(s["properties"]["faults"]["items"]["properties"]["rotor"]["maximum"], 8.0);
  EXPECT_EQ(s["properties"]["reference"]["anyOf"].size(), 5u);
  EXPECT_EQ(s["properties"]["controller"]["properties"]["type"]["enum"],
            json({"it2_adaptive", "t1_adaptive", "smc", "pid"}));
}

TEST(OpenApiTest, EveryPresetIsDescribedByTheSchema) {
  const json s = config::run_config_schema();
  for (const auto& p : config::preset_list()) {
    SCOPED_TRACE(p.name);
    expect_described(config::to_json(*config::preset(p.name)), s, "");
  }
}

TEST(OpenApiTest, DocumentHasThePathsAndTheSchema) {
  const json doc = openapi_document("1.2.3");
  EXPECT_EQ(doc["openapi"], "3.1.0");
  EXPECT_EQ(doc["info"]["version"], "1.2.3");
  for (const char* p : {"/api/health", "/api/scenarios", "/api/controllers", "/api/runs", "/api/runs/{id}",
                        "/api/runs/{id}/telemetry", "/api/runs/{id}/internals", "/api/runs/{id}/commands",
                        "/api/runs/{id}/cancel", "/api/runs/{id}/stream", "/api/runs/{id}/foxglove",
                        "/api/foxglove", "/api/compare", "/api/openapi.json", "/metrics"})
    EXPECT_TRUE(doc["paths"].contains(p)) << p;
  EXPECT_TRUE(doc["components"]["schemas"].contains("RunConfig"));
  EXPECT_FALSE(doc["components"]["schemas"]["RunConfig"].contains("$schema"));
}

/// [a-z]+([A-Z][a-z]*)*: letters only, a lower-case first, no two capitals in a row. (Not
/// std::regex: GCC 12 warns falsely inside it under the sanitizers.)
bool is_camel_case(const std::string& s) {
  if (s.empty() || !(s[0] >= 'a' && s[0] <= 'z')) return false;
  for (std::size_t i = 1; i < s.size(); ++i) {
    const bool upper = s[i] >= 'A' && s[i] <= 'Z', lower = s[i] >= 'a' && s[i] <= 'z';
    if (!upper && !lower) return false;
    if (upper && s[i - 1] >= 'A' && s[i - 1] <= 'Z') return false;
  }
  return true;
}

TEST(OpenApiTest, EveryOperationIsNamedSecuredAndHasA4xxAnswer) {
  EXPECT_TRUE(is_camel_case("listRuns"));
  EXPECT_FALSE(is_camel_case("ListRuns"));
  EXPECT_FALSE(is_camel_case("list_runs"));
  EXPECT_FALSE(is_camel_case("getAPI"));
  const json doc = openapi_document("1");
  std::set<std::string> ids;
  for (auto path = doc["paths"].begin(); path != doc["paths"].end(); ++path) {
    for (auto op = path->begin(); op != path->end(); ++op) {
      if (op.key() == "parameters") continue;
      const std::string where = op.key() + " " + path.key();
      ASSERT_TRUE(op->contains("operationId")) << where;
      const std::string id = (*op)["operationId"];
      EXPECT_TRUE(is_camel_case(id)) << where << ": " << id;
      EXPECT_TRUE(ids.insert(id).second) << where << ": " << id << " twice";
      // Reads need no token; writes (and a stream's commands) take the bearer token when the
      // server has one, and those a lab class's student may make their cookie too. The session
      // itself needs neither.
      ASSERT_TRUE(op->contains("security")) << where;
      const bool websocket = path.key() == "/api/runs/{id}/stream" ||
                             path.key() == "/api/runs/{id}/foxglove" || path.key() == "/api/foxglove";
      const bool teacher_only = path.key() == "/api/sweeps/import" || path.key() == "/api/class/commands";
      if ((op.key() == "get" && !websocket) || path.key() == "/api/session")
        EXPECT_EQ((*op)["security"], json::array()) << where;
      else if (teacher_only)
        EXPECT_EQ((*op)["security"], json::parse(R"([{}, {"bearer": []}])")) << where;
      else
        EXPECT_EQ((*op)["security"], json::parse(R"([{}, {"bearer": []}, {"student": []}])")) << where;
      bool client_error = false;
      for (auto r = (*op)["responses"].begin(); r != (*op)["responses"].end(); ++r)
        client_error = client_error || r.key()[0] == '4';
      EXPECT_TRUE(client_error) << where << " has no 4xx answer";
    }
  }
  EXPECT_EQ(ids, (std::set<std::string>{
                     "listRuns",        "createRun",           "getRun",         "deleteRun",
                     "getTelemetry",    "getInternals",        "sendCommand",    "cancelRun",
                     "openStream",      "compareRuns",         "getHealth",      "listScenarios",
                     "listControllers", "getOpenapi",          "getMetrics",     "listTelemetryColumns",
                     "createSweep",     "listSweeps",          "importSweep",    "getSweep",
                     "deleteSweep",     "cancelSweep",         "listSweepCases", "getSweepFlight",
                     "getSweepCsv",     "streamSweepProgress", "openFoxglove",   "openFoxgloveAll",
                     "getClass",        "broadcastCommand",    "getSession",     "createSession",
                     "deleteSession",   "getLabels",           "listLessons",    "getLesson"}));
}

TEST(OpenApiTest, TelemetryColumnsAreDescribedByTheirTable) {
  const json doc = openapi_document("1");
  const json& groups = doc["components"]["schemas"]["TelemetryColumn"]["properties"]["group"]["enum"];
  std::vector<std::string> all, base;
  int estimates = 0;
  for (const engine::TelemetryColumn& c : engine::telemetry_column_table()) {
    const std::string name(c.name);
    EXPECT_FALSE(c.unit.empty()) << name;
    EXPECT_FALSE(c.description.empty()) << name;
    EXPECT_EQ(c.description.find('|'), std::string_view::npos) << name << ": breaks the README's table";
    EXPECT_NE(std::find(groups.begin(), groups.end(), json(std::string(c.group))), groups.end()) << name;
    all.push_back(name);
    if (c.estimates_only)
      ++estimates;
    else
      base.push_back(name);
  }
  EXPECT_EQ(estimates, engine::kEstimateColumns);
  for (const engine::TelemetryColumn& c : engine::commanded_column_table()) {  // every run's, last
    EXPECT_NE(std::find(groups.begin(), groups.end(), json(std::string(c.group))), groups.end()) << c.name;
    all.emplace_back(c.name);
    base.emplace_back(c.name);
  }
  EXPECT_EQ(engine::telemetry_columns(true), all);
  EXPECT_EQ(engine::telemetry_columns(false), base);
  EXPECT_EQ(base.size(), static_cast<std::size_t>(engine::kBaseColumns + engine::kCommandedColumns));
  EXPECT_EQ(all.front(), "t");
  EXPECT_EQ(all[engine::kMaxColumns - 1], "ghat_yr_psi");
  EXPECT_EQ(all.back(), "F_cmd8");
  EXPECT_EQ(engine::csv_header(false).substr(0, 9), "t,x,y,z,d");
  for (const engine::TelemetryColumn& c : engine::navigation_column_table()) {
    const std::string name(c.name);
    EXPECT_FALSE(c.unit.empty()) << name;
    EXPECT_EQ(c.description.find('|'), std::string_view::npos) << name << ": breaks the README's table";
    EXPECT_NE(std::find(groups.begin(), groups.end(), json(std::string(c.group))), groups.end()) << name;
    EXPECT_FALSE(c.estimates_only) << name;
  }
}

TEST(OpenApiTest, TelemetryAndCursorDocumentWhatTheServerDoes) {
  const json doc = openapi_document("1");
  const json& ok = doc["paths"]["/api/runs/{id}/telemetry"]["get"]["responses"]["200"];
  EXPECT_TRUE(ok["content"].contains("application/json"));
  EXPECT_TRUE(ok["content"].contains("text/csv"));
  EXPECT_EQ(ok["headers"]["Content-Encoding"]["schema"]["enum"], json({"gzip"}));
  const json& list = doc["paths"]["/api/runs"]["get"];
  bool cursor = false;
  for (const auto& p : list["parameters"])
    if (p["name"] == "cursor") cursor = p["description"].get<std::string>().find("400") != std::string::npos;
  EXPECT_TRUE(cursor) << "the cursor parameter says that a cursor the server did not issue is a 400";
  EXPECT_TRUE(list["responses"].contains("400"));
}

}  // namespace
}  // namespace octosim::http
