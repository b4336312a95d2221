#pragma once
/// The verdict (sim/flight_verdict.hpp) as the words of a run's status reason and its events.

#include <string>

#include "sim/feasibility.hpp"
#include "sim/flight_verdict.hpp"

namespace octosim::engine {

/// "infeasible: from t = 60 s the rotors left give at most 0.97 × the wrench the reference needs
/// (thrust margin -1.1 N of 35.3 N), judged on the true plant"; empty for no cause.
std::string verdict_sentence(const sim::VerdictMetrics& v);

/// The detail of the `infeasible` event at the first infeasible control step.
std::string infeasible_detail(const sim::Feasibility& f);

}  // namespace octosim::engine
