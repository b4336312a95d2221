#pragma once
/// The OpenAPI 3.1 description of the server (GET /api/openapi.json, api/openapi.yaml): the
/// paths are written here, the run config's schema is generated from config/fields.hpp.

#include <nlohmann/json_fwd.hpp>
#include <string>

namespace octosim::http {

nlohmann::json openapi_document(const std::string& version);
/// Adds the /api/sweeps paths and their schemas (openapi_sweeps.cpp).
void add_sweep_openapi(nlohmann::json& doc);
/// Adds the /api/class paths and their schemas (openapi_class.cpp).
void add_class_openapi(nlohmann::json& doc);
/// Adds /api/session, the owners of runs and sweeps and a lab class's answers (openapi_session.cpp).
void add_session_openapi(nlohmann::json& doc);
/// Adds /api/lessons and the lessons' schemas (openapi_lessons.cpp).
void add_lesson_openapi(nlohmann::json& doc);

}  // namespace octosim::http
