#pragma once
/// A human label and unit for every run-config field, by its JSON Pointer, written by a visitor
/// of config/fields.hpp (so a field cannot be labelled that the parser does not read): the names
/// a sweep's axes, the dashboard's forms and tables show instead of `/disturbances/wind_scale`.

#include <string>
#include <vector>

namespace octosim::config {

struct FieldLabel {
  std::string pointer;  // "/disturbances/wind_scale"; a list item's index is `*` ("/faults/*/at")
  std::string label;    // "wind scale"; the context below the top-level block in parentheses: "c (x)"
  std::string unit;     // as fields.hpp gives it ("m/s²", "rad"); "" for a plain number
  std::string meaning;  // fields.hpp's description
};

/// Every leaf field of the run config (the reference's fields of every reference type), in the
/// order of fields.hpp. A fixed-length array's elements are listed each ("/controller/x/gamma/0").
const std::vector<FieldLabel>& field_labels();

}  // namespace octosim::config
