#pragma once
/// RFC 9457 problem details: every error response of the server is application/problem+json
/// with type, title, status, detail and, for bad input, errors: [{pointer, detail}] for a field
/// of the body (a JSON Pointer) or [{parameter, detail}] for a query parameter (its name).

#include <string>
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

}  // namespace octosim::http
