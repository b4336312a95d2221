#pragma once
/// Helpers of the config tests.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "config/run_config_json.hpp"

namespace octosim::config::testing {

/// The one error of a document, as "pointer: detail" (or "ok"); more than one fails the test.
inline std::string error_of(const nlohmann::json& doc) {
  const ParseResult r = parse_run_config(doc);
  if (r.ok()) return "ok";
  EXPECT_EQ(r.errors.size(), 1u) << r.errors[0].message();
  return r.errors[0].message();
}

}  // namespace octosim::config::testing
