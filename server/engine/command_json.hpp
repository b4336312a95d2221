#pragma once
/// Parses a live command message ({"type":"command","id":"c1","command":"gust",...}) into an
/// engine::Command, with the same JSON Pointer errors as the run config.

#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <vector>

#include "config/run_config_json.hpp"
#include "engine/command.hpp"

namespace octosim::engine {

struct CommandParse {
  std::optional<Command> command;
  std::vector<config::FieldError> errors;
};

/// `require_type`: WebSocket messages carry "type":"command"; the REST body may omit it.
CommandParse parse_command(const nlohmann::json& doc, bool require_type);

}  // namespace octosim::engine
