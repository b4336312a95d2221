// The /api/lessons part of the OpenAPI document: the guided experiments of lessons/ (their
// format: lessons/README.md), merged into it by openapi_document.
#include <nlohmann/json.hpp>

#include "http/openapi.hpp"

namespace octosim::http {

namespace {

constexpr const char* kLessons = R"json({
  "schemas": {
    "LessonSummary": {
      "type": "object", "additionalProperties": false, "required": ["id", "title", "goal", "order"],
      "properties": {
        "id": {"type": "string", "pattern": "^[a-z0-9][a-z0-9_-]{0,63}$", "description": "the lesson file's name without .json"},
        "title": {"type": "string"}, "goal": {"type": "string", "description": "what the student learns, in two sentences"},
        "order": {"type": "number", "description": "its place in the list (lessons are listed by order, then id)"}
      }
    },
    "LessonProblem": {
      "type": "object", "additionalProperties": false, "required": ["file", "pointer", "detail"],
      "description": "why a lesson file was left out",
      "properties": {
        "file": {"type": "string", "description": "its name in the lessons folder"},
        "pointer": {"type": "string", "description": "the field (JSON Pointer in the file), empty for the whole file"},
        "detail": {"type": "string"}
      }
    },
    "LessonList": {
      "type": "object", "additionalProperties": false, "required": ["lessons", "problems"],
      "properties": {
        "lessons": {"type": "array", "items": {"$ref": "#/components/schemas/LessonSummary"}},
        "problems": {"type": "array", "items": {"$ref": "#/components/schemas/LessonProblem"}}
      }
    },
    "Lesson": {
      "type": "object", "additionalProperties": false, "required": ["id", "title", "goal", "runs", "knobs", "watch", "questions"],
      "properties": {
        "id": {"type": "string"}, "title": {"type": "string"}, "goal": {"type": "string"}, "order": {"type": "number"},
        "runs": {"type": "array", "minItems": 1, "maxItems": 8, "items": {
          "type": "object", "additionalProperties": false, "required": ["key", "label", "config", "complete"],
          "properties": {
            "key": {"type": "string", "description": "the run's name in the answers' templates"},
            "label": {"type": "string"},
            "config": {"type": "object", "description": "the run as the lesson's file gives it: a scenario and the fields it changes (a RunConfig)"},
            "complete": {"$ref": "#/components/schemas/RunConfig", "description": "the same, complete: what POST /api/runs flies"}
          }
        }},
        "knobs": {"type": "array", "maxItems": 8, "items": {
          "type": "object", "additionalProperties": false, "required": ["run", "pointer", "label", "value"],
          "description": "a number the student may change before launching",
          "properties": {"run": {"type": "string"}, "pointer": {"type": "string", "description": "JSON Pointer into the run's config"}, "label": {"type": "string"}, "value": {"type": "number", "description": "its value in the complete config"}}
        }},
        "watch": {"type": "array", "items": {"type": "string"}, "description": "the dashboard panels to watch (their data-panel names)"},
        "questions": {"type": "array", "minItems": 3, "maxItems": 3, "items": {
          "type": "object", "additionalProperties": false, "required": ["question", "answer"],
          "properties": {"question": {"type": "string"}, "answer": {"type": "string", "description": "a template over the runs' metrics and events (lessons/README.md), filled in by the dashboard"}}
        }}
      }
    }
  },
  "paths": {
    "/api/lessons": {
      "get": {
        "operationId": "listLessons", "summary": "the lessons of the server's lessons folder (serve --lessons), and the files left out with why", "security": [],
        "responses": {"200": {"description": "the lessons", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/LessonList"}}}}, "431": {"$ref": "#/components/responses/HeadersTooLarge"}}
      }
    },
    "/api/lessons/{id}": {
      "get": {
        "operationId": "getLesson", "summary": "one lesson: its runs, knobs, panels to watch and questions with their answers' templates", "security": [],
        "parameters": [{"name": "id", "in": "path", "required": true, "schema": {"type": "string"}}],
        "responses": {
          "200": {"description": "the lesson", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Lesson"}}}},
          "404": {"$ref": "#/components/responses/Problem"}, "431": {"$ref": "#/components/responses/HeadersTooLarge"}
        }
      }
    }
  }
})json";

}  // namespace

void add_lesson_openapi(nlohmann::json& doc) {
  const nlohmann::json part = nlohmann::json::parse(kLessons);
  for (auto it = part["schemas"].begin(); it != part["schemas"].end(); ++it)
    doc["components"]["schemas"][it.key()] = it.value();
  for (auto it = part["paths"].begin(); it != part["paths"].end(); ++it) doc["paths"][it.key()] = it.value();
}

}  // namespace octosim::http
