#pragma once
/// The JSON Schemas of the export's topics: foxglove's own (npm @foxglove/schemas, the same
/// names and fields) and the parts our octosim.* schemas are built from.

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace octosim::export_ {

/// {"title": title, "type": "object", "properties": ..., "required": ...} (no title when null).
nlohmann::ordered_json schema_object(const char* title, nlohmann::ordered_json properties,
                                     std::vector<std::string> required);

}  // namespace octosim::export_
