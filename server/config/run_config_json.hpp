#pragma once
/// The edge where JSON becomes a RunConfig: one parser shared by the command line, REST and
/// WebSocket. Precedence: the preset named by `scenario`, then the fields given. Unknown fields
/// are errors. Every error names its field as a JSON Pointer and says why.

#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "config/run_config.hpp"

namespace octosim::config {

/// What is wrong and where: a field of a JSON document (by JSON Pointer) or, at the HTTP edge,
/// a query parameter (by name; the pointer is then unused, since a parameter is not in a document).
struct FieldError {
  std::string pointer;         // RFC 6901, "" for the whole document
  std::string detail;          // "must be > 0, got -1"
  std::string parameter = {};  // a query parameter's name ("limit"), or "" for a field of a document
  static FieldError of_parameter(std::string name, std::string detail) {
    return FieldError{"", std::move(detail), std::move(name)};
  }
  std::string message() const {
    if (!parameter.empty()) return "query parameter " + parameter + ": " + detail;
    // "" is the whole document; "/" would name the key "" (RFC 6901), so the detail stands alone.
    return pointer.empty() ? detail : pointer + ": " + detail;
  }
};

struct ParseResult {
  std::optional<RunConfig> config;
  std::vector<FieldError> errors;
  bool ok() const { return config.has_value(); }
};

/// The shortest text that reads back as exactly x, as every message quotes a number: plain
/// digits for 1e-5 <= |x| < 1e16 (200000, 0.0001), else an unpadded exponent (1e-7, 1e21).
std::string shortest(double x);

/// What a JSON value is, for "got ..." in a message: a string quoted (cut after 40 bytes), a
/// number as written, true/false/null, "an empty array", "an array of 3 items", "an object of 2
/// fields".
std::string describe_json(const nlohmann::json& j);

/// A key as one JSON Pointer token (RFC 6901: "~" → "~0", "/" → "~1").
std::string escape_pointer_token(std::string_view key);

/// Parses a JSON object (the whole run config).
ParseResult parse_run_config(const nlohmann::json& doc);
/// Parses JSON text from outside (every request body, WebSocket message, config file and --set
/// value goes through here), refusing nesting deeper than max_depth and a key repeated in one
/// object ({"pointer": "/plant/mass", "detail": "duplicate key"}); a syntax error has pointer "".
std::optional<FieldError> parse_json_text(std::string_view text, int max_depth, nlohmann::json& out);

/// Parses JSON text; a syntax error is reported with pointer "" and the byte offset.
ParseResult parse_run_config_text(std::string_view text, int max_depth = 32);

/// The complete, normalised config: every field, with defaults filled in.
nlohmann::json to_json(const RunConfig& config);

/// Sets `path` (dot-separated, e.g. "plant.mass") in doc to `value` parsed as JSON, else as a
/// string (the command line's --set). Returns an error for a path through a non-object.
std::optional<FieldError> apply_override(nlohmann::json& doc, std::string_view assignment);

/// Cross-field checks run after parsing (dt_control a multiple of dt_plant, ordered waypoints...).
std::vector<FieldError> validate(const RunConfig& config);

}  // namespace octosim::config
