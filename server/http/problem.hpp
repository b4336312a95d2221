#pragma once
/// RFC 9457 problem details: every error response of the server is application/problem+json
/// with type, title, status, detail and, for bad input, errors: [{pointer, detail}] for a field
/// of the body (a JSON Pointer) or [{parameter, detail}] for a query parameter (its name).

#include <string>
#include <string_view>
#include <vector>

#include "config/run_config_json.hpp"
#include "http/http_types.hpp"

namespace octosim::http {

inline constexpr const char* kProblemJson = "application/problem+json";

/// The reason phrase of a status code ("Not Found").
const char* status_title(int status);

/// A problem response. `slug` names the problem type (urn:octosim:problem:<slug>); empty means
/// about:blank, whose title is the status's reason phrase.
Response problem(int status, std::string detail, std::string slug = "",
                 const std::vector<config::FieldError>& errors = {});

/// The 400 for a bad query parameter, every route's: type urn:octosim:problem:bad-parameter,
/// detail "query parameter <name>: <why>", errors [{"parameter": name, "detail": why}].
/// `why` says what is wanted and, where it helps, what was given ("must be an integer in
/// [1, 1000], got \"x\"").
Response query_problem(const std::string& name, const std::string& why);
/// The same for a query string whose percent-escapes do not decode: names the first parameter
/// (by its raw key) with a malformed escape. Call when parse_query(raw_query) gave nullopt.
Response query_escape_problem(std::string_view raw_query);
/// A value the client gave, for a message: a JSON string literal, cut after 64 bytes ("…").
std::string quote_input(std::string_view given);

}  // namespace octosim::http
