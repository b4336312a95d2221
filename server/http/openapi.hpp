#pragma once
/// The OpenAPI 3.1 description of the server (GET /api/openapi.json, api/openapi.yaml): the
/// paths are written here, the run config's schema is generated from config/fields.hpp.

#include <nlohmann/json_fwd.hpp>
#include <string>

namespace octosim::http {

nlohmann::json openapi_document(const std::string& version);

}  // namespace octosim::http
