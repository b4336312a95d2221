#pragma once
/// JSON Pointers (RFC 6901) into a run config document, as a sweep spec's grid, draws and `same`
/// name the fields a case sets: split into tokens, set in a document, compared by prefix.

#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "config/run_config_json.hpp"

namespace octosim::sweep {

/// "/a/b" -> {"a", "b"}; nullopt (with why) for text that is not an RFC 6901 pointer to a field.
std::optional<std::vector<std::string>> split_pointer(const std::string& p, std::string& why);

/// Sets `value` at `tokens` in `doc` (a run config document as given). Missing objects are
/// created (the parser merges them with the preset); a missing list is copied from `expanded`
/// (the same config normalised) first, since a list replaces the preset's whole. An error names
/// the run config's pointer where the path cannot go on.
std::optional<config::FieldError> set_at(nlohmann::json& doc, const nlohmann::json* expanded,
                                         const std::vector<std::string>& tokens, const nlohmann::json& value);

/// True when pointer `e` is `p` or inside it ("/plant/mass" is under "/plant").
bool under(const std::string& e, const std::string& p);

}  // namespace octosim::sweep
