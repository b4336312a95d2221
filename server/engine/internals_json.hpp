#pragma once
/// The JSON of a subsystem's insides (docs: README "Controller internals"; the contract of
/// issue 14): the body of GET /api/runs/{id}/internals (plus "run"), what
/// `octosim run --internals AXIS --at T` prints, and the WebSocket's internals message (plus
/// "type"). Numbers that are not finite are null; arrays have exactly 7 or 49 entries.

#include <nlohmann/json.hpp>

#include "engine/internals.hpp"

namespace octosim::engine {

nlohmann::json internals_to_json(const InternalsSnapshot& snapshot);

}  // namespace octosim::engine
