// The OpenAPI description of a lab class (http/access.hpp): /api/session, the owner of runs and
// sweeps, ?owner=, and the 403 and 429 answers a student may get.
#include <nlohmann/json.hpp>

#include "http/openapi.hpp"

namespace octosim::http {

namespace {

constexpr const char* kSchemas = R"json({
  "Owner": {
    "type": ["object", "null"], "additionalProperties": false, "required": ["id", "name"],
    "description": "the student who created it (serve --students), by the id and the name of their identity then; null for no owner: the teacher's, or a server not in students mode",
    "properties": {"id": {"$ref": "#/components/schemas/StudentId"}, "name": {"type": "string", "minLength": 1}}
  },
  "StudentId": {"type": "string", "pattern": "^[0-9a-f]{32}$", "description": "128 random bits, hex"},
  "Session": {
    "type": "object", "additionalProperties": false, "required": ["mode", "identity"],
    "properties": {
      "mode": {"type": "string", "enum": ["open", "token", "students"], "description": "open: everyone may do everything; token: only the teacher (the token) writes; students: a lab class, each student owns their runs"},
      "limits": {
        "type": "object", "additionalProperties": false, "required": ["live_runs", "runs_per_minute"],
        "description": "students mode only: each student's limits (0: none)",
        "properties": {"live_runs": {"type": "integer", "minimum": 0}, "runs_per_minute": {"type": "integer", "minimum": 0}}
      },
      "identity": {
        "description": "who the request comes from: a student (their octosim_student cookie, students mode only), the teacher (Authorization: Bearer <token>), or null",
        "oneOf": [
          {"type": "object", "additionalProperties": false, "required": ["kind", "id", "name"], "properties": {"kind": {"const": "student"}, "id": {"$ref": "#/components/schemas/StudentId"}, "name": {"type": "string"}}},
          {"type": "object", "additionalProperties": false, "required": ["kind"], "properties": {"kind": {"const": "teacher"}}},
          {"type": "null"}
        ]
      }
    }
  },
  "SessionRequest": {
    "type": "object", "additionalProperties": false, "required": ["name"],
    "properties": {"name": {"type": "string", "description": "1 to 40 characters after trimming white space, no control characters"}}
  }
})json";

constexpr const char* kSessionPath = R"json({
  "get": {
    "operationId": "getSession", "summary": "the server's mode and who this request comes from", "security": [],
    "responses": {"200": {"description": "the mode and the identity", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Session"}}}}, "431": {"$ref": "#/components/responses/HeadersTooLarge"}}
  },
  "post": {
    "operationId": "createSession", "summary": "a lab class: give this browser a student identity (or a new name for the one it has)",
    "description": "Answers with Set-Cookie: octosim_student=base64url(payload).base64url(HMAC-SHA-256(key, payload)); Max-Age=604800; Path=/; HttpOnly; SameSite=Strict. The payload is {v, id, name, iat}; the key is the server's, kept in its database (a restart keeps identities valid). A browser that already has an identity keeps its id (and its runs) under the new name. 409 when the server is not in students mode; 403 from another site's Origin.",
    "security": [],
    "requestBody": {"required": true, "content": {"application/json": {"schema": {"$ref": "#/components/schemas/SessionRequest"}}}},
    "responses": {
      "201": {"description": "a new identity", "headers": {"Set-Cookie": {"schema": {"type": "string"}}}, "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Session"}}}},
      "200": {"description": "the same identity, renamed", "headers": {"Set-Cookie": {"schema": {"type": "string"}}}, "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Session"}}}},
      "400": {"$ref": "#/components/responses/Problem"}, "403": {"$ref": "#/components/responses/Problem"},
      "409": {"$ref": "#/components/responses/Problem"}, "413": {"$ref": "#/components/responses/Problem"},
      "415": {"$ref": "#/components/responses/Problem"}, "429": {"$ref": "#/components/responses/RetryLater"},
      "431": {"$ref": "#/components/responses/HeadersTooLarge"}
    }
  },
  "delete": {
    "operationId": "deleteSession", "summary": "forget this browser's identity (the cookie is cleared; its runs stay its owner's)", "security": [],
    "responses": {"204": {"description": "cleared", "headers": {"Set-Cookie": {"schema": {"type": "string"}}}}, "431": {"$ref": "#/components/responses/HeadersTooLarge"}}
  }
})json";

}  // namespace

void add_session_openapi(nlohmann::json& doc) {
  using nlohmann::json;
  auto& components = doc["components"];
  const json schemas = json::parse(kSchemas);
  for (auto it = schemas.begin(); it != schemas.end(); ++it) components["schemas"][it.key()] = it.value();
  components["securitySchemes"]["student"] = {
      {"type", "apiKey"},
      {"in", "cookie"},
      {"name", "octosim_student"},
      {"description", "a student's identity in a lab class (POST /api/session)"}};
  const json owner_ref = {{"$ref", "#/components/schemas/Owner"}};
  for (const char* s : {"RunSummary", "Run", "RunCreated", "SweepSummary"})
    components["schemas"][s]["properties"]["owner"] = owner_ref;
  components["schemas"]["RunCreated"]["required"].push_back("owner");

  auto& paths = doc["paths"];
  paths["/api/session"] = json::parse(kSessionPath);
  paths["/api/runs"]["get"]["parameters"].push_back(
      {{"name", "owner"},
       {"in", "query"},
       {"schema", {{"type", "string"}}},
       {"description",
        "only this student's runs: their id, or me (the caller's own, which needs a student identity); "
        "anything else is a 400 naming owner"}});
  const json problem = {{"$ref", "#/components/responses/Problem"}};
  const json students =
      json::array({json::object(), {{"bearer", json::array()}}, {{"student", json::array()}}});
  // Writes a student may make: creating (theirs), and changing what is theirs (403 not-owner).
  for (const auto& [path, method] :
       std::initializer_list<std::pair<const char*, const char*>>{{"/api/runs", "post"},
                                                                  {"/api/runs/{id}", "delete"},
                                                                  {"/api/runs/{id}/commands", "post"},
                                                                  {"/api/runs/{id}/cancel", "post"},
                                                                  {"/api/sweeps", "post"},
                                                                  {"/api/sweeps/{id}", "delete"},
                                                                  {"/api/sweeps/{id}/cancel", "post"}}) {
    json& op = paths[path][method];
    op["security"] = students;
    if (std::string(method) != "post" || std::string(path).ends_with("}/commands") ||
        std::string(path).ends_with("/cancel"))
      op["responses"]["403"] = problem;
  }
  paths["/api/sweeps/import"]["post"]["responses"]["403"] = problem;
  for (const char* ws : {"/api/runs/{id}/stream", "/api/runs/{id}/foxglove", "/api/foxglove"}) {
    auto& d = paths[ws]["get"]["description"];
    d = d.get<std::string>() +
        " With --students, a student's socket (their cookie at the upgrade) may command the runs they own; a "
        "command to another's is answered with an error naming its owner.";
    paths[ws]["get"]["security"] = students;
  }
  auto& info = doc["info"]["description"];
  info =
      info.get<std::string>() +
      " With --students (a lab class, with --token as the teacher's), a student's identity is the "
      "octosim_student cookie from POST /api/session: students create runs and sweeps, which are theirs, "
      "and only their owner or the teacher may command, cancel or delete them (403 not-owner); per-student "
      "limits answer 429 with Retry-After.";
}

}  // namespace octosim::http
