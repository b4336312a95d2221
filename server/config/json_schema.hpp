#pragma once
/// The JSON Schema (2020-12) of the run config, written by a visitor of config/fields.hpp, so
/// the schema and the parser cannot disagree: every object is additionalProperties: false,
/// every number carries its range, every enumeration its names.

#include <nlohmann/json_fwd.hpp>

namespace octosim::config {

/// The schema of the run config document (POST /api/runs, `octosim run CONFIG.json`).
nlohmann::json run_config_schema();

}  // namespace octosim::config
