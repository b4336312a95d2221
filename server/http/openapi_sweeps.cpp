// The /api/sweeps part of the OpenAPI document (issue 12), merged into it by openapi_document.
#include <nlohmann/json.hpp>

#include "http/openapi.hpp"

namespace octosim::http {

namespace {

constexpr const char* kSweeps = R"json({
  "parameters": {
    "SweepId": {"name": "id", "in": "path", "required": true, "schema": {"$ref": "#/components/schemas/RunId"}, "description": "a sweep's id (the same form as a run's)"}
  },
  "schemas": {
    "SweepSpec": {
      "type": "object", "required": ["base"],
      "description": "many flights from one run config: base (a run config with scenario), controllers (each case flown by each, on the same draws), grid (JSON Pointer -> values, full factorial), random {n, seed, draws: pointer -> {dist: uniform|normal|loguniform|integer|choice, min, max, mean, sd, values}}, metrics, success {max_abs_error: {axis: m}}, telemetry (none | {every: N} | failures), max_cases. Every flight is validated as a run config before anything flies; errors name the spec's pointer.",
      "properties": {
        "name": {"type": "string"}, "base": {"type": "object"}, "controllers": {"type": "array"}, "grid": {"type": "object"},
        "random": {"type": "object"}, "metrics": {"type": "array", "items": {"type": "string"}}, "success": {"type": "object"},
        "telemetry": {}, "max_cases": {"type": "integer", "minimum": 1}
      }
    },
    "SweepProgress": {
      "type": "object", "additionalProperties": false,
      "required": ["status", "flights_done", "flights_total", "fraction", "cases_done", "cases_total", "completed", "diverged", "grounded", "crashed", "rate_flights_per_s", "elapsed_s", "eta_s", "queue_position"],
      "properties": {
        "status": {"$ref": "#/components/schemas/Status"},
        "flights_done": {"type": "integer", "minimum": 0}, "flights_total": {"type": "integer", "minimum": 0},
        "fraction": {"type": "number", "minimum": 0, "maximum": 1},
        "cases_done": {"type": "integer", "minimum": 0}, "cases_total": {"type": "integer", "minimum": 0},
        "completed": {"type": "integer", "minimum": 0}, "diverged": {"type": "integer", "minimum": 0}, "grounded": {"type": "integer", "minimum": 0}, "crashed": {"type": "integer", "minimum": 0},
        "rate_flights_per_s": {"type": "number", "minimum": 0, "description": "flights per second [1/s]: while running, of this flying; once over, flights recorded / elapsed_s"},
        "elapsed_s": {"type": "number", "minimum": 0, "description": "[s] while running, since this flying began; once over, finished_at - started_at, which span the flying only: a resumed sweep's include the pause, a sweep merged or imported from files runs from the earliest start to the latest finish of the files that brought its flights, and an import that adds no flight changes neither (0 when unknown)"},
        "eta_s": {"type": ["number", "null"], "description": "time left at the current rate [s], while running"},
        "queue_position": {"type": "integer", "minimum": 0, "description": "while queued: 1 is next; else 0"}
      }
    },
    "SweepLinks": {
      "type": "object", "additionalProperties": false, "required": ["self", "cases", "results_csv", "progress", "cancel"],
      "properties": {"self": {"type": "string"}, "cases": {"type": "string"}, "results_csv": {"type": "string"}, "progress": {"type": "string"}, "cancel": {"type": "string"}}
    },
    "SweepSummary": {
      "type": "object",
      "required": ["id", "name", "status", "spec_hash", "created_at", "started_at", "finished_at", "n_cases", "n_flights", "flights_recorded", "error", "progress", "links"],
      "properties": {
        "id": {"$ref": "#/components/schemas/RunId"}, "name": {"type": "string"}, "status": {"$ref": "#/components/schemas/Status"},
        "spec_hash": {"type": "string"}, "created_at": {"type": "number"}, "started_at": {"type": ["number", "null"]}, "finished_at": {"type": ["number", "null"]},
        "shard_index": {"type": "integer"}, "shard_count": {"type": "integer"},
        "n_cases": {"type": "integer"}, "n_flights": {"type": "integer"}, "shard_flights": {"type": "integer"}, "flights_recorded": {"type": "integer"},
        "error": {"type": ["string", "null"]}, "version": {"type": "string"}, "git_commit": {"type": "string"},
        "progress": {"$ref": "#/components/schemas/SweepProgress"}, "links": {"$ref": "#/components/schemas/SweepLinks"},
        "spec": {"type": "object", "description": "the normalised spec"}
      }
    },
    "Quantiles": {
      "type": "object", "required": ["n", "mean", "sd", "min", "p5", "p25", "p50", "p75", "p95", "max"],
      "description": "over the flights whose value is defined; null for what n does not define. In a sweep's aggregates, missing counts the completed flights whose run report lacks the metric or holds null (fdi/* without fdi.enabled, estimation/* without an estimator, settling_time without a step)",
      "properties": {"n": {"type": "integer"}, "missing": {"type": "integer", "minimum": 0}, "mean": {"type": ["number", "null"]}, "sd": {"type": ["number", "null"]}, "min": {"type": ["number", "null"]}, "p5": {"type": ["number", "null"]}, "p25": {"type": ["number", "null"]}, "p50": {"type": ["number", "null"]}, "p75": {"type": ["number", "null"]}, "p95": {"type": ["number", "null"]}, "max": {"type": ["number", "null"]}}
    },
    "Sweep": {
      "allOf": [{"$ref": "#/components/schemas/SweepSummary"}],
      "type": "object", "required": ["spec", "controllers", "metrics", "params"],
      "properties": {
        "controllers": {"type": "array", "items": {"type": "string"}, "description": "labels; a flight's controller_index indexes this"},
        "metrics": {"type": "array", "items": {"type": "string"}}, "params": {"type": "array", "items": {"type": "string"}, "description": "the pointers a case sets"},
        "aggregates": {
          "type": "object", "description": "absent with ?aggregates=false",
          "properties": {
            "controllers": {"type": "array", "items": {"type": "object", "required": ["label", "flights", "success_rate", "success_ci95", "metrics"],
              "properties": {"label": {"type": "string"}, "flights": {"type": "integer"}, "completed": {"type": "integer"}, "diverged": {"type": "integer"}, "grounded": {"type": "integer"}, "crashed": {"type": "integer"}, "successes": {"type": "integer"},
                "causes": {"type": "object", "description": "the diverged and grounded flights by the judge's cause (true plant): infeasible, saturated, grounded, unstable", "additionalProperties": {"type": "integer"}},
                "success_rate": {"type": ["number", "null"]}, "success_ci95": {"type": "array"}, "metrics": {"type": "object", "additionalProperties": {"$ref": "#/components/schemas/Quantiles"}}}}},
            "paired": {"type": "array", "description": "controller a minus controller b on the same cases, per metric: n, mean, sd, ci95"},
            "worst": {"type": "array"}
          }
        }
      }
    },
    "Flight": {
      "type": "object", "required": ["case", "controller", "controller_index", "params", "status", "success", "sim_time", "metrics", "error", "run_id"],
      "properties": {
        "case": {"type": "integer", "minimum": 0}, "controller": {"type": "string"}, "controller_index": {"type": "integer", "minimum": 0},
        "params": {"type": "object", "description": "pointer -> value"}, "status": {"type": "string", "enum": ["completed", "diverged", "grounded", "crashed"]},
        "success": {"type": "boolean"}, "sim_time": {"type": "number", "description": "[s]"}, "metrics": {"type": "object", "additionalProperties": {"type": ["number", "null"]}},
        "error": {"type": ["string", "null"]}, "run_id": {"type": ["string", "null"], "description": "the run of its kept telemetry"},
        "config": {"type": "object", "description": "its run config: POST it to /api/runs to fly it again with full telemetry"}
      }
    }
  },
  "paths": {
    "/api/sweeps": {
      "post": {
        "operationId": "createSweep", "summary": "queue a sweep (validated whole first)", "security": [{}, {"bearer": []}],
        "requestBody": {"required": true, "description": "a spec of up to 4 MiB (other JSON bodies: 64 KiB)", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/SweepSpec"}}}},
        "responses": {
          "202": {"description": "queued", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/SweepSummary"}}}},
          "400": {"$ref": "#/components/responses/Problem"}, "401": {"$ref": "#/components/responses/Problem"}, "413": {"description": "the spec is larger than 4 MiB (type urn:octosim:problem:body-too-large)", "content": {"application/problem+json": {"schema": {"$ref": "#/components/schemas/Problem"}}}},
          "415": {"$ref": "#/components/responses/Problem"}, "431": {"$ref": "#/components/responses/HeadersTooLarge"}, "503": {"$ref": "#/components/responses/Problem"}
        }
      },
      "get": {
        "operationId": "listSweeps", "summary": "every sweep, newest first", "security": [],
        "responses": {"200": {"description": "sweeps", "content": {"application/json": {"schema": {"type": "object", "required": ["sweeps"], "properties": {"sweeps": {"type": "array", "items": {"$ref": "#/components/schemas/SweepSummary"}}}}}}}, "431": {"$ref": "#/components/responses/HeadersTooLarge"}}
      }
    },
    "/api/sweeps/import": {
      "post": {
        "operationId": "importSweep", "summary": "add the sweeps of a sweep file (octosim sweep run/merge's sweep.db) to the server: idempotent", "security": [{}, {"bearer": []}],
        "requestBody": {"required": true, "content": {"application/vnd.sqlite3": {"schema": {"type": "string", "format": "binary"}}, "application/octet-stream": {"schema": {"type": "string", "format": "binary"}}}},
        "responses": {
          "201": {"description": "imported", "content": {"application/json": {"schema": {"type": "object", "required": ["ids", "flights_added"], "properties": {"ids": {"type": "array", "items": {"$ref": "#/components/schemas/RunId"}}, "flights_added": {"type": "integer"}, "links": {"type": "array"}}}}}},
          "400": {"$ref": "#/components/responses/Problem"}, "401": {"$ref": "#/components/responses/Problem"}, "413": {"$ref": "#/components/responses/Problem"}, "415": {"$ref": "#/components/responses/Problem"}, "431": {"$ref": "#/components/responses/HeadersTooLarge"}
        }
      }
    },
    "/api/sweeps/{id}": {
      "parameters": [{"$ref": "#/components/parameters/SweepId"}],
      "get": {
        "operationId": "getSweep", "summary": "a sweep: progress, spec, aggregates per controller and paired, worst flights", "security": [],
        "parameters": [
          {"name": "aggregates", "in": "query", "schema": {"type": "boolean"}, "description": "false: without them (cheaper)"},
          {"name": "worst_by", "in": "query", "schema": {"type": "string"}, "description": "the metric ranking the worst flights (default: the first)"},
          {"name": "worst_n", "in": "query", "schema": {"type": "integer", "minimum": 0, "maximum": 1000}}
        ],
        "responses": {"200": {"description": "the sweep", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Sweep"}}}}, "400": {"$ref": "#/components/responses/Problem"}, "404": {"$ref": "#/components/responses/Problem"}, "431": {"$ref": "#/components/responses/HeadersTooLarge"}}
      },
      "delete": {
        "operationId": "deleteSweep", "summary": "delete a finished sweep, its flights and their kept runs", "security": [{}, {"bearer": []}],
        "responses": {"204": {"description": "deleted"}, "401": {"$ref": "#/components/responses/Problem"}, "404": {"$ref": "#/components/responses/Problem"}, "409": {"$ref": "#/components/responses/Problem"}, "431": {"$ref": "#/components/responses/HeadersTooLarge"}}
      }
    },
    "/api/sweeps/{id}/cancel": {
      "parameters": [{"$ref": "#/components/parameters/SweepId"}],
      "post": {
        "operationId": "cancelSweep", "summary": "stop a queued or running sweep (its recorded flights stay)", "security": [{}, {"bearer": []}],
        "responses": {"202": {"description": "cancelling"}, "401": {"$ref": "#/components/responses/Problem"}, "404": {"$ref": "#/components/responses/Problem"}, "409": {"$ref": "#/components/responses/Problem"}, "431": {"$ref": "#/components/responses/HeadersTooLarge"}}
      }
    },
    "/api/sweeps/{id}/cases": {
      "parameters": [{"$ref": "#/components/parameters/SweepId"}],
      "get": {
        "operationId": "listSweepCases", "summary": "the recorded flights, paged, sortable by any of the sweep's metrics", "security": [],
        "parameters": [
          {"name": "sort", "in": "query", "schema": {"type": "string"}, "description": "case (default) or one of the sweep's metrics; undefined values last"},
          {"name": "order", "in": "query", "schema": {"type": "string", "enum": ["asc", "desc"]}},
          {"name": "controller", "in": "query", "schema": {"type": "string"}, "description": "one controller's flights: its label (as in the sweep's controllers, e.g. pid or pid#2) or its index (0, 1, ...)"},
          {"name": "status", "in": "query", "schema": {"type": "string", "enum": ["completed", "diverged", "grounded", "crashed"]}},
          {"name": "limit", "in": "query", "schema": {"type": "integer", "minimum": 1, "maximum": 1000}},
          {"name": "offset", "in": "query", "schema": {"type": "integer", "minimum": 0}}
        ],
        "responses": {"200": {"description": "a page", "content": {"application/json": {"schema": {"type": "object", "required": ["total", "offset", "cases"], "properties": {"total": {"type": "integer"}, "offset": {"type": "integer"}, "cases": {"type": "array", "items": {"$ref": "#/components/schemas/Flight"}}}}}}}, "400": {"$ref": "#/components/responses/Problem"}, "404": {"$ref": "#/components/responses/Problem"}, "431": {"$ref": "#/components/responses/HeadersTooLarge"}}
      }
    },
    "/api/sweeps/{id}/cases/{case}/{controller}": {
      "parameters": [{"$ref": "#/components/parameters/SweepId"},
        {"name": "case", "in": "path", "required": true, "schema": {"type": "integer", "minimum": 0}},
        {"name": "controller", "in": "path", "required": true, "schema": {"type": "string"}, "description": "its label in the sweep's controllers (percent-encoded: pid%232) or its index"}],
      "get": {
        "operationId": "getSweepFlight", "summary": "one flight with its run config", "security": [],
        "responses": {"200": {"description": "the flight", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Flight"}}}}, "404": {"$ref": "#/components/responses/Problem"}, "431": {"$ref": "#/components/responses/HeadersTooLarge"}}
      }
    },
    "/api/sweeps/{id}/results.csv": {
      "parameters": [{"$ref": "#/components/parameters/SweepId"}],
      "get": {
        "operationId": "getSweepCsv", "summary": "one row per flight (case, controller, parameters, status, success, metrics, error), streamed; the same as octosim sweep report --csv", "security": [],
        "responses": {"200": {"description": "CSV", "content": {"text/csv": {"schema": {"type": "string"}}}}, "404": {"$ref": "#/components/responses/Problem"}, "431": {"$ref": "#/components/responses/HeadersTooLarge"}}
      }
    },
    "/api/sweeps/{id}/progress": {
      "parameters": [{"$ref": "#/components/parameters/SweepId"}],
      "get": {
        "operationId": "streamSweepProgress", "summary": "server-sent events: `progress` (SweepProgress) on each change, `end` ({status}) once the sweep is over", "security": [],
        "responses": {"200": {"description": "an event stream", "content": {"text/event-stream": {"schema": {"type": "string"}}}}, "404": {"$ref": "#/components/responses/Problem"}, "431": {"$ref": "#/components/responses/HeadersTooLarge"}}
      }
    }
  }
})json";

}  // namespace

void add_sweep_openapi(nlohmann::json& doc) {
  const nlohmann::json part = nlohmann::json::parse(kSweeps);
  for (const auto& [k, v] : part["parameters"].items()) doc["components"]["parameters"][k] = v;
  for (const auto& [k, v] : part["schemas"].items()) doc["components"]["schemas"][k] = v;
  for (const auto& [k, v] : part["paths"].items()) doc["paths"][k] = v;
}

}  // namespace octosim::http
