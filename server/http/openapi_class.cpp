// The /api/class part of the OpenAPI document (issue 22: the teacher's class view), merged into
// it by openapi_document.
#include <nlohmann/json.hpp>

#include "http/openapi.hpp"

namespace octosim::http {

namespace {

constexpr const char* kClass = R"json({
  "schemas": {
    "ClassTile": {
      "type": "object", "additionalProperties": false,
      "required": ["id", "name", "owner", "scenario", "controller", "status", "paused", "pace", "t", "progress", "tracking_error_m", "tracking_error_axes_m", "position_m", "trace"],
      "properties": {
        "id": {"$ref": "#/components/schemas/RunId"},
        "name": {"type": "string"},
        "owner": {"description": "who launched it (students mode), or null", "oneOf": [{"type": "null"}, {"type": "object", "required": ["id", "name"], "properties": {"id": {"type": "string"}, "name": {"type": "string"}}}]},
        "scenario": {"type": "string"}, "controller": {"type": "string"},
        "status": {"type": "string", "enum": ["queued", "running"]},
        "paused": {"type": "boolean"},
        "pace": {"type": "number", "minimum": 0},
        "t": {"type": "number", "description": "simulated time reached [s]"},
        "progress": {"type": "number", "minimum": 0, "maximum": 1},
        "queue_position": {"type": "integer", "minimum": 1, "description": "its place in the queue, while queued (when the server reports one)"},
        "tracking_error_m": {"type": ["number", "null"], "minimum": 0, "description": "|p - p_ref| [m] at the latest recorded row; null before the first"},
        "tracking_error_axes_m": {"oneOf": [{"type": "null"}, {"type": "object", "required": ["x", "y", "z"], "properties": {"x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}}}], "description": "p - p_ref per axis [m]"},
        "position_m": {"oneOf": [{"type": "null"}, {"type": "object", "required": ["x", "y", "z"], "properties": {"x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}}}]},
        "trace": {
          "type": "object", "additionalProperties": false, "required": ["t", "x", "y", "x_ref", "y_ref"],
          "description": "the x-y path of the last `window` simulated seconds and its reference, at most `points` rows evenly spaced, the latest row last; rounded to 1 mm and 1 ms",
          "properties": {
            "t": {"type": "array", "items": {"type": "number"}}, "x": {"type": "array", "items": {"type": "number"}},
            "y": {"type": "array", "items": {"type": "number"}}, "x_ref": {"type": "array", "items": {"type": "number"}},
            "y_ref": {"type": "array", "items": {"type": "number"}}
          }
        }
      }
    },
    "ClassView": {
      "type": "object", "additionalProperties": false, "required": ["count", "runs"],
      "properties": {"count": {"type": "integer", "minimum": 0}, "runs": {"type": "array", "items": {"$ref": "#/components/schemas/ClassTile"}}}
    },
    "Broadcast": {
      "type": "object", "additionalProperties": false, "required": ["sent", "acks"],
      "properties": {
        "sent": {"type": "integer", "minimum": 0, "description": "runs that applied the command"},
        "acks": {"type": "array", "items": {
          "type": "object", "additionalProperties": false, "required": ["run", "ok", "command"],
          "properties": {"run": {"$ref": "#/components/schemas/RunId"}, "ok": {"type": "boolean"}, "command": {"type": "string"},
            "t": {"type": "number", "description": "the simulated time it was applied at [s] (ok)"}, "detail": {"type": "string", "description": "why it was not (not ok)"}}
        }}
      }
    }
  },
  "paths": {
    "/api/class": {
      "get": {
        "operationId": "getClass", "summary": "every live run (queued or running) as a tile of the teacher's class view, oldest first", "security": [],
        "description": "Built from the engine's live state (no store read per row): each run's status, the tracking error at its latest row and a short x-y trace. Cheap enough to poll at 1-2 Hz with a hundred live runs.",
        "parameters": [
          {"name": "points", "in": "query", "schema": {"type": "integer", "minimum": 2, "maximum": 200, "default": 120}, "description": "at most this many trace points per run"},
          {"name": "window", "in": "query", "schema": {"type": "number", "exclusiveMinimum": 0, "maximum": 600, "default": 30}, "description": "the trace's span [s of simulated time], back from the latest row"}
        ],
        "responses": {
          "200": {"description": "the tiles", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/ClassView"}}}},
          "400": {"$ref": "#/components/responses/Problem"}, "431": {"$ref": "#/components/responses/HeadersTooLarge"}
        }
      }
    },
    "/api/class/commands": {
      "post": {
        "operationId": "broadcastCommand", "summary": "one live command (as POST /api/runs/{id}/commands) to every running run; each records it as its own event",
        "description": "Queued runs have no flight yet and are left out. With --token (and in students mode) only the teacher's token may send it.",
        "security": [{}, {"bearer": []}],
        "requestBody": {"required": true, "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Command"}}}},
        "responses": {
          "200": {"description": "sent; one ack per running run", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Broadcast"}}}},
          "400": {"$ref": "#/components/responses/Problem"}, "401": {"$ref": "#/components/responses/Problem"}, "403": {"$ref": "#/components/responses/Problem"},
          "413": {"$ref": "#/components/responses/Problem"}, "431": {"$ref": "#/components/responses/HeadersTooLarge"}
        }
      }
    }
  }
})json";

}  // namespace

void add_class_openapi(nlohmann::json& doc) {
  const nlohmann::json part = nlohmann::json::parse(kClass);
  for (const auto& [k, v] : part["schemas"].items()) doc["components"]["schemas"][k] = v;
  for (const auto& [k, v] : part["paths"].items()) doc["paths"][k] = v;
}

}  // namespace octosim::http
